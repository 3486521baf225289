"""dec_common.aot: a kernel set compiled ahead of time loads without numba and computes what the Python does."""
import subprocess
import sys

import numpy as np

from dec_common import aot


def scaled_sum(values, factor):
    total = 0.0
    for v in values:
        total += v * factor
    return total


def clipped(values, limit):
    out = np.empty_like(values)
    for i in range(values.shape[0]):
        out[i] = min(values[i], limit)
    return out


KERNELS = aot.KernelSet("aot_test_kernels", {
    "scaled_sum": (scaled_sum, "f8(f8[::1], f8)"),
    "clipped": (clipped, "i4[::1](i4[::1], i4)"),
})


def test_a_compiled_set_loads_in_a_process_without_numba_and_matches_python(tmp_path):
    assert aot.load(KERNELS, tmp_path) is None                   # not built yet: the caller falls back
    path = aot.build(KERNELS, tmp_path)
    assert path == KERNELS.path(tmp_path) and path.is_file()
    values = np.linspace(-1.0, 2.0, 7)
    ints = np.arange(-3, 9, dtype=np.int32)
    # a fresh process in which importing numba fails: the module needs only numpy
    script = (
        "import sys; sys.modules['numba'] = None\n"
        "import numpy as np\n"
        "from dec_common import aot\n"
        f"sys.path.insert(0, {str(__file__.rsplit('/', 1)[0])!r})\n"
        "from test_aot import KERNELS\n"
        f"m = aot.load(KERNELS, {str(tmp_path)!r})\n"
        "print(m.scaled_sum(np.linspace(-1.0, 2.0, 7), 3.0))\n"
        "print(m.clipped(np.arange(-3, 9, dtype=np.int32), 4).tolist())\n")
    out = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    total, clip = out.stdout.splitlines()
    assert float(total) == scaled_sum(values, 3.0)
    assert eval(clip) == clipped(ints, 4).tolist()


def test_the_key_follows_the_source_and_the_signature():
    other = aot.KernelSet("aot_test_kernels", {**KERNELS.functions, "clipped": (clipped, "i8[::1](i8[::1], i8)")})
    assert other.key() != KERNELS.key() and other.module_name() != KERNELS.module_name()
    assert KERNELS.key() == aot.KernelSet("aot_test_kernels", dict(KERNELS.functions)).key()
    assert KERNELS.path().parent == aot.cache_dir()


def test_a_module_that_is_not_an_extension_does_not_load(tmp_path):
    KERNELS.path(tmp_path).write_bytes(b"not an ELF file")
    assert aot.load(KERNELS, tmp_path) is None
