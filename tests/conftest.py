import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))


def pytest_configure(config):
    """On a new machine (or after an edit of a kernel module), compile the kernels once, in
    parallel, before the test processes start: otherwise every xdist worker, and every test
    subprocess that starts before the cache is full, compiles the same kernels again."""
    if hasattr(config, "workerinput"):  # an xdist worker: its controller did it
        return
    from recon.simulation.compiled import compile_kernels

    compile_kernels(stream=sys.__stderr__)
