"""The fused log-posterior's numba disk cache follows the model kernel's source."""

import pytest


def test_fused_disk_cache_is_keyed_on_the_model_kernels_source_too(tmp_path):
    """The fused functions inline the model's point kernel: numba keys its disk cache on the
    defining file only, so a changed kernel source must change the fused cache's stamp (a
    stale cache once gave an ulp-level mismatch after the kernel's arithmetic changed)."""
    pytest.importorskip("numba")
    import os
    import types

    import numba

    from gvfit.fitting import _fused_numba
    from gvfit.model import _numba_kernels
    from gvfit.model._kernel import watch_sources

    st = os.stat(_numba_kernels.__file__)
    for disp in (_fused_numba.fused_log_posterior, _fused_numba.de_block):
        own, deps = disp._cache._cache_file._source_stamp
        assert deps == ((st.st_mtime, st.st_size),)

    dep = tmp_path / "dep.py"
    dep.write_text("x = 1\n")
    module = types.SimpleNamespace(__file__=str(dep))

    def stamp() -> object:
        disp = numba.njit(cache=True)(_fused_numba.fused_log_posterior.py_func)
        return watch_sources(disp, module)._cache._cache_file._source_stamp

    before = stamp()
    dep.write_text("x = 2 + 1\n")
    assert stamp() != before
