"""ViscElPhys corrected at the sheared periodic boundary, in Python: a reference law.

YADE 2023.02a's Law2_ScGeom_ViscElPhys_Basic adds the image velocity with the wrong sign
for contacts across a sheared boundary (docs/upstream/viscel-lees-edwards-image-velocity.md):
its relative velocity is v_true + 2 shiftVel there.  This engine runs every step between
the InteractionLoop and NewtonIntegrator and, for those contacts only (shiftVel != 0),
replaces what the stock law did by the same law with the right velocity:

    vs, vn     the true tangential and normal relative velocities (stock minus 2 shiftVel)
    S_pre      = S_stock + ks dt (vs_true - vs_stock)     (the same rotated history)
    Fn         = max(0, kn delta + cn vn_true)
    S          = S_pre capped at mu Fn (then no tangential dashpot), else S_pre + cs vs_true
and applies the difference to both bodies' forces and torques.  To know S_stock before any
cap, the stock law is kept from capping these contacts (their tangensOfFrictionAngle is set
huge) and the cap is applied here with the true mu; phys.shearForce and phys.normalForce
hold the true values afterwards, so the stress and the next step start from them.  When the
stock law's own (wrong) normal force vanished it still zeroes the shear force: the history
is then rebuilt from the last true value, turned onto the new tangent plane with its
magnitude kept (as LAMMPS does), instead of YADE's exact rotation.  Inner
contacts (shiftVel = 0) are never touched: they stay bit for bit the stock law's.

Cost: a Python loop every step over the interactions across the z boundary (their list is
rebuilt only when the collider runs); use it at small N (a reference for the comparison of
laws, issue 3), not for production runs.
"""
NO_CAP = 1e100


class BoundaryFix:
    def __init__(self, O, mu, full_scan=False):
        self.O, self.tan = O, mu
        self.history = {}                   # (id1, id2) -> the true elastic shear force
        self.corrected = 0                  # boundary contacts corrected in the last step
        self.full_scan = full_scan          # True: look at every interaction every step
        self._key, self._tilt, self._candidates = None, 0.0, []

    def candidates(self):
        """The interactions that may need a correction: those whose image is displaced
        along the sheared direction (cellDist with a z component), real or not yet, and
        those still marked (Python's `for i in O.interactions` sees only the real ones, so the
        list is built from O.interactions.all(False)).  Interactions are created and erased, and the cell flipped,
        only when the collider runs, so the list (in the container's order, which keeps the
        force sums in the order of a full scan) is rebuilt only then, or when the velocity
        gradient changes (the end of the shrink phase)."""
        from yade._minieigenHP import Vector3
        from yade.wrapper import InsertionSortCollider
        O = self.O
        if self.full_scan:
            return O.interactions
        collider = next(e for e in O.engines if isinstance(e, InsertionSortCollider))
        h = O.cell.hSize
        key = (collider.numAction, collider.numReinit, len(O.interactions), tuple(O.cell.velGrad))
        if key != self._key or abs(h[1, 2] - self._tilt) > 0.25 * h[2, 2]:      # a flip
            gv = O.cell.velGrad * O.cell.prevHSize
            self._candidates = [i for i in O.interactions.all(False)      # real or not yet
                                if (gv * Vector3(*i.cellDist)).squaredNorm() > 0
                                or (i.isReal and i.phys.tangensOfFrictionAngle == NO_CAP)]
        self._key, self._tilt = key, h[1, 2]
        return self._candidates

    def step(self):
        from yade._minieigenHP import Vector3
        O = self.O
        if not O.periodic:
            return
        dt = O.dt
        gv = O.cell.velGrad * O.cell.prevHSize
        h = O.cell.hSize
        seen = {}
        for i in self.candidates():
            if not i.isReal:
                continue
            cd = Vector3(*i.cellDist)
            shift_vel = gv * cd
            ph = i.phys
            key = (i.id1, i.id2)
            marked = ph.tangensOfFrictionAngle == NO_CAP
            if shift_vel.squaredNorm() == 0.0 and not marked:
                continue
            g = i.geom
            b1, b2 = O.bodies[i.id1].state, O.bodies[i.id2].state
            n = g.normal
            c1, c2 = g.contactPoint - b1.pos, g.contactPoint - b2.pos - h * cd
            rel_stock = (b1.vel + b1.angVel.cross(c1)) - (b2.vel + b2.angVel.cross(c2)) + shift_vel
            rel_true = rel_stock - 2.0 * shift_vel
            vn_s, vn_t = n.dot(rel_stock), n.dot(rel_true)
            vs_s, vs_t = rel_stock - vn_s * n, rel_true - vn_t * n
            fn_s = ph.normalForce.norm()                   # what the stock law used (clipped)
            # the stock law's elastic shear force before its cap, and whether it capped:
            # with the cap disabled (marked) it caps only when its normal force is 0
            if not marked:                                 # first step: no history
                s_pre_stock = ph.ks * dt * vs_s
                capped = s_pre_stock.norm() > ph.tangensOfFrictionAngle * fn_s
            elif fn_s > 0.0:
                s_pre_stock, capped = Vector3(ph.shearForce), False
            else:                                          # zeroed by the stock cap: rebuild
                prev = self.history.get(key, Vector3.Zero)
                t = prev - n.dot(prev) * n                 # onto the new tangent plane,
                if t.norm() > 0:                           # magnitude kept (LAMMPS-like)
                    t = t * (prev.norm() / t.norm())
                s_pre_stock, capped = t + ph.ks * dt * vs_s, True
            f_stock = ph.normalForce + (ph.shearForce if capped else ph.shearForce + ph.cs * vs_s)
            s_pre = s_pre_stock + ph.ks * dt * (vs_t - vs_s)
            fn_t = max(0.0, ph.kn * g.penetrationDepth + ph.cn * vn_t)
            cap = self.tan * fn_t
            if s_pre.norm() > cap:
                s_true = s_pre * (cap / s_pre.norm())
                f_true = fn_t * n + s_true
            else:
                s_true = s_pre
                f_true = fn_t * n + s_true + ph.cs * vs_t
            d = f_true - f_stock                       # on body 2; -d on body 1
            O.forces.addF(i.id2, d)
            O.forces.addF(i.id1, -d)
            O.forces.addT(i.id1, -c1.cross(d))
            O.forces.addT(i.id2, c2.cross(d))
            ph.shearForce = s_true
            ph.normalForce = fn_t * n
            # keep the stock law from capping while the image velocity is wrong; a contact
            # whose image stopped moving (the shrink phase ended) gets its friction back
            moving = shift_vel.squaredNorm() > 0
            ph.tangensOfFrictionAngle = NO_CAP if moving else self.tan
            if moving:
                seen[key] = s_true
        self.history = seen
        self.corrected = len(seen)


def friction(ph):
    """The true friction coefficient of a contact: the active correction's mu where the stock
    law's cap is disabled (a boundary contact, marked NO_CAP), the stored one elsewhere.

    Parameters
    ----------
    ph : yade.ViscElPhys

    Returns
    -------
    float
    """
    tan = ph.tangensOfFrictionAngle
    return _ACTIVE["fix"].tan if tan == NO_CAP else tan


def true_force_on_2(O, i):
    """The corrected law's total contact force on body 2 (for the stress): the stored (true)
    normal and elastic shear forces plus the tangential dashpot with the true relative
    velocity when the contact does not slide.

    Parameters
    ----------
    O : yade.Omega
    i : yade.Interaction

    Returns
    -------
    yade.Vector3
        N.
    """
    from yade._minieigenHP import Vector3
    ph, g = i.phys, i.geom
    cd = Vector3(*i.cellDist)
    shift_vel = (O.cell.velGrad * O.cell.prevHSize) * cd
    b1, b2 = O.bodies[i.id1].state, O.bodies[i.id2].state
    c1, c2 = g.contactPoint - b1.pos, g.contactPoint - b2.pos - O.cell.hSize * cd
    rel = (b1.vel + b1.angVel.cross(c1)) - (b2.vel + b2.angVel.cross(c2)) - shift_vel
    vs = rel - g.normal.dot(rel) * g.normal
    sliding = ph.shearForce.norm() >= ph.normalForce.norm() * friction(ph) * (1 - 1e-12)
    f = ph.normalForce + ph.shearForce
    return f if sliding else f + ph.cs * vs


_ACTIVE = {}


def install(O, mu):
    """Register the engine's state where its PyRunner finds it (yade's __main__).  Call it again
    after loading a checkpoint (the PyRunner is saved with the scene, the state not).

    Parameters
    ----------
    O : yade.Omega
    mu : float
        The sliding friction coefficient the correction caps at.

    Returns
    -------
    yade.PyRunner
        To put between the InteractionLoop and NewtonIntegrator.
    """
    import __main__
    from yade.wrapper import PyRunner
    fix = BoundaryFix(O, mu)
    __main__.granshear_viscel_fix = fix
    _ACTIVE["fix"] = fix
    return PyRunner(command="granshear_viscel_fix.step()", iterPeriod=1, label="viscel_boundary_fix")
