"""Base, lid and baffles of the standard-boundary (baffled) box, in a periodic YADE cell.

YADE 2023.02a's periodic collider aborts on a Wall or on a box one period wide, and lets
particles through a box bigger than the period (notes section 3, P6).  Every body here is
therefore a box shorter than half the cell in each direction:
* base and lid: 3 x 3 square tiles of side L/3, one diameter thick;
* baffles: a plate of height h = 2 d and thickness t = d across the flow direction (along
  x), as 3 segments of length L/3; the base baffle at y = L/2, the lid baffle at y = 0.
The cell is periodic in x and y; it is made tall in z (base and lid well inside it), so
nothing interacts across its z boundary.

Geometry (documented in the result file): H is the distance between the base's top plane
z_base and the lid's bottom plane z_lid; the filling fraction is the particle volume over
the free volume between them, L^2 H - 2 L t h (baffles excluded).
"""
import math


class Box:
    def __init__(self, O, L, H, H0, d, wall_mat):
        from yade import utils
        self._dims(O, L, H, d)
        self.z_base = 2.0 * d
        self.z_lid0 = self.z_base + H0       # the lid starts high for the packing
        self.Lz = self.z_lid0 + H0 + 4.0 * d
        O.periodic = True
        O.cell.setBox(L, L, self.Lz)
        a = L / 3.0
        self.base, self.lid = [], []
        for i in range(3):
            for j in range(3):
                c = ((i + 0.5) * a, (j + 0.5) * a)
                self.base.append(O.bodies.append(utils.box((c[0], c[1], self.z_base - self.t / 2),
                                                           (a / 2, a / 2, self.t / 2), fixed=True,
                                                           material=wall_mat, color=(0.3, 0.3, 0.8))))
                self.lid.append(O.bodies.append(utils.box((c[0], c[1], self.z_lid0 + self.t / 2),
                                                          (a / 2, a / 2, self.t / 2), fixed=True,
                                                          material=wall_mat, color=(0.8, 0.3, 0.3))))
        for i in range(3):
            x = (i + 0.5) * a
            self.base.append(O.bodies.append(utils.box((x, L / 2, self.z_base + self.h / 2),
                                                       (a / 2, self.tb / 2, self.h / 2), fixed=True,
                                                       material=wall_mat, color=(0.3, 0.3, 0.8))))
            self.lid.append(O.bodies.append(utils.box((x, 0.0, self.z_lid0 - self.h / 2),
                                                      (a / 2, self.tb / 2, self.h / 2), fixed=True,
                                                      material=wall_mat, color=(0.8, 0.3, 0.3))))
        self.walls = set(self.base) | set(self.lid)

    def _dims(self, O, L, H, d):
        self.O, self.L, self.H, self.d = O, L, H, d
        self.t = d                           # tile thickness
        self.h, self.tb = 2.0 * d, d         # baffle height and thickness

    @classmethod
    def reattach(cls, O, geometry, wall_ids, H, d):
        """The Box of a scene loaded from a checkpoint (its bodies exist already)."""
        box = cls.__new__(cls)
        box._dims(O, geometry["L_m"], H, d)
        box.z_base, box.Lz = geometry["z_base_m"], geometry["Lz_cell_m"]
        box.base, box.lid = list(wall_ids["base"]), list(wall_ids["lid"])
        box.walls = set(box.base) | set(box.lid)
        return box

    @property
    def z_lid(self):
        """The lid's bottom plane now (the lid tiles move rigidly)."""
        b = self.O.bodies[self.lid[0]]
        return b.state.pos[2] - self.t / 2

    def free_volume(self):
        return self.L * self.L * (self.z_lid - self.z_base) - 2.0 * self.L * self.tb * self.h

    def lattice_sites(self, N, rng):
        """N sites of a regular lattice between the baffle tips of base and lid (so no site
        touches a baffle), n x n in x and y and as many layers as needed; vacancies random."""
        n = max(1, int(math.floor(self.L / (1.05 * self.d))))
        layers = int(math.ceil(N / float(n * n)))
        z0, z1 = self.z_base + self.h + 0.55 * self.d, self.z_lid0 - self.h - 0.55 * self.d
        if layers > 1 and (z1 - z0) / (layers - 1) < 1.05 * self.d:
            raise ValueError("the packing lattice does not fit: %d layers in %.3g m" % (layers, z1 - z0))
        dz = (z1 - z0) / max(layers - 1, 1)
        a = self.L / n
        sites = [((i + 0.5) * a, (j + 0.5) * a, z0 + k * dz) for k in range(layers) for i in range(n) for j in range(n)]
        keep = sorted(rng.choice(len(sites), size=N, replace=False))
        return [sites[k] for k in keep]

    def set_lid_velocity(self, v):
        from yade._minieigenHP import Vector3
        for b in self.lid:
            self.O.bodies[b].state.vel = Vector3(*v)

    def forces(self, ids):
        from yade._minieigenHP import Vector3
        f = Vector3.Zero
        for b in ids:
            f = f + self.O.forces.f(b)
        return f

    def escapes(self, particles):
        """Particles whose centre lies outside the gap between base and lid by more than a
        radius: they went through a wall."""
        zb, zl, R = self.z_base, self.z_lid, self.d / 2.0
        return sum(1 for b in particles if not (zb - R < self.O.bodies[b].state.pos[2] < zl + R))

    def geometry(self):
        return {"L_m": self.L, "H_m": self.z_lid - self.z_base, "aspect_H_L": (self.z_lid - self.z_base) / self.L,
                "Lz_cell_m": self.Lz, "z_base_m": self.z_base, "z_lid_m": self.z_lid,
                "baffle_height_m": self.h, "baffle_thickness_m": self.tb, "tile_side_m": self.L / 3.0,
                "tile_thickness_m": self.t, "free_volume_m3": self.free_volume(),
                "definitions": "H: base top plane to lid bottom plane; phi: particle volume over"
                               " L^2 H minus the two baffles"}
