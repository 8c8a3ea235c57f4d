"""A single-node SLURM cluster on this machine, for tests: munged, slurmctld and slurmd as
child processes in the foreground, with one generated slurm.conf, all stopped at the end.

    with LocalCluster(cpus=2) as cl:       # sets SLURM_CONF for child processes
        subprocess.run(["sbatch", ...], env=cl.env)

Needs Debian's slurm-wlm and munge (make test-slurm installs them) and root, as CI has.
Ports are picked free on the loopback interface; everything lives in one temporary folder.
"""
import os
import shutil
import socket
import subprocess
import tempfile
import time


def free_port():
    """A TCP port free on 127.0.0.1 now.

    Returns
    -------
    int
    """
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


CONF = """ClusterName=granshear-local
SlurmctldHost={host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket={dir}/munge.socket
CredType=cred/munge
StateSaveLocation={dir}/state
SlurmdSpoolDir={dir}/spool
SlurmctldPidFile={dir}/slurmctld.pid
SlurmdPidFile={dir}/slurmd.pid
SlurmctldPort={ctld_port}
SlurmdPort={slurmd_port}
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
ReturnToService=2
MpiDefault=none
JobCompType=jobcomp/none
AccountingStorageType=accounting_storage/none
SlurmctldLogFile={dir}/slurmctld.log
SlurmdLogFile={dir}/slurmd.log
SlurmctldTimeout=30
SlurmdTimeout=30
MinJobAge=2
KillWait=5
NodeName={host} CPUs={cpus} RealMemory={mem_mb} State=UNKNOWN
PartitionName=local Nodes={host} Default=YES MaxTime=INFINITE State=UP
"""


class LocalCluster:
    def __init__(self, cpus, mem_mb=8000):
        self.cpus, self.mem_mb = cpus, mem_mb
        self.procs = []

    def __enter__(self):
        self.dir = tempfile.mkdtemp(prefix="granshear-slurm-")
        for sub in ("state", "spool"):
            os.makedirs(os.path.join(self.dir, sub))
        key = os.path.join(self.dir, "munge.key")
        with open(key, "wb") as f:
            f.write(os.urandom(1024))
        os.chmod(key, 0o600)
        host = socket.gethostname().split(".")[0]
        conf = os.path.join(self.dir, "slurm.conf")
        with open(conf, "w") as f:
            f.write(CONF.format(host=host, dir=self.dir, ctld_port=free_port(), slurmd_port=free_port(),
                                cpus=self.cpus, mem_mb=self.mem_mb))
        self.env = dict(os.environ, SLURM_CONF=conf)
        log = open(os.path.join(self.dir, "daemons.out"), "w")
        self.procs.append(subprocess.Popen(
            ["munged", "-F", "--force", "--key-file=" + key, "--socket=" + os.path.join(self.dir, "munge.socket"),
             "--pid-file=" + os.path.join(self.dir, "munged.pid"), "--log-file=" + os.path.join(self.dir, "munged.log"),
             "--seed-file=" + os.path.join(self.dir, "munge.seed")], stdout=log, stderr=log, env=self.env, stdin=subprocess.DEVNULL))
        self._wait_for(lambda: os.path.exists(os.path.join(self.dir, "munge.socket")), "munged")
        self.procs.append(subprocess.Popen(["slurmctld", "-D", "-i"], stdout=log, stderr=log, env=self.env,
                                           stdin=subprocess.DEVNULL))
        self.procs.append(subprocess.Popen(["slurmd", "-D"], stdout=log, stderr=log, env=self.env,
                                           stdin=subprocess.DEVNULL))
        self._wait_for(self._idle, "the node to come up idle", 60)
        return self

    def _idle(self):
        out = subprocess.run(["sinfo", "-h", "-o", "%t"], capture_output=True, text=True, env=self.env)
        return out.returncode == 0 and out.stdout.strip() in ("idle", "mix", "alloc")

    def _wait_for(self, cond, what, timeout=20):
        t0 = time.time()
        while time.time() - t0 < timeout:
            for p in self.procs:
                if p.poll() is not None:
                    raise RuntimeError("%s exited early (%s); see %s" % (p.args[0], p.returncode, self.dir))
            if cond():
                return
            time.sleep(0.2)
        raise RuntimeError("timed out waiting for %s; logs in %s" % (what, self.dir))

    def __exit__(self, *exc):
        for p in reversed(self.procs):
            if p.poll() is None:
                p.terminate()
        for p in reversed(self.procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        if not any(exc):
            shutil.rmtree(self.dir, ignore_errors=True)
        return False
