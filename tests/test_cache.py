"""The cache runs only what it built; its locks and the plant's resources are handled safely."""

from __future__ import annotations

import ctypes
import os
import platform
import zipfile

import pytest
import torch

from quadnn import cache
from quadnn.compiled import aot, batchlast
from quadnn.locking import locked


class Twice(torch.nn.Module):
    def forward(self, y):
        return (2.0 * y,)


@pytest.fixture
def private_cache(tmp_path, monkeypatch):
    root = tmp_path / "cache"
    root.mkdir(mode=0o700)
    monkeypatch.setenv("QUADNN_CACHE", str(root))
    monkeypatch.setattr(aot, "_LOADED", {})
    return root


@pytest.mark.slow
def test_a_planted_artifact_under_the_expected_name_is_not_loaded(private_cache):
    path = aot.cache_dir() / "tiny-k1.pt2"
    path.write_bytes(b"planted: not built by quadnn")  # no build record
    runner = aot.compiled(Twice(), (torch.ones(3, 2, dtype=torch.float64),), [True], "k1", "tiny")
    assert path.read_bytes()[:7] != b"planted" and cache.verified(path)  # rebuilt and recorded
    (out,) = runner.run(torch.full((4, 2), 3.0, dtype=torch.float64))
    torch.testing.assert_close(out, torch.full((4, 2), 6.0, dtype=torch.float64))  # and it is the real one
    # an artifact swapped after it was recorded is not loaded either
    aot._LOADED.clear()
    path.write_bytes(path.read_bytes() + b"tampered")
    assert not cache.verified(path)
    aot.compiled(Twice(), (torch.ones(3, 2, dtype=torch.float64),), [True], "k1", "tiny")
    assert cache.verified(path)


@pytest.mark.slow
def test_a_tampered_layout_sidecar_or_a_symlinked_artifact_is_rebuilt_not_loaded(private_cache, tmp_path):
    example = (torch.ones(3, 2, dtype=torch.float64),)
    aot.compiled(Twice(), example, [True], "k2", "tiny")
    path = aot.cache_dir() / "tiny-k2.pt2"
    layout = path.with_suffix(".layout")
    assert cache.verified(path) and cache.verified(layout)  # the sidecar has its own record
    layout.write_text('{"in_last": [true], "out_last": [true]}')  # tampered: the wrong layout
    aot._LOADED.clear()
    runner = aot.compiled(Twice(), example, [True], "k2", "tiny")  # rebuilt, not "every job fails"
    assert cache.verified(layout) and runner.in_last == [False]
    (out,) = runner.run(torch.full((4, 2), 3.0, dtype=torch.float64))
    torch.testing.assert_close(out, torch.full((4, 2), 6.0, dtype=torch.float64))
    # an artifact replaced by a symlink to a copy with a valid record is refused at the open (O_NOFOLLOW)
    elsewhere = tmp_path / "elsewhere.pt2"
    elsewhere.write_bytes(path.read_bytes())
    path.unlink()
    path.symlink_to(elsewhere)
    assert not cache.verified(path)
    with pytest.raises(cache.CacheError, match="does not match its build record"):
        with cache.trusted(path):
            pass


def test_only_the_users_own_unwritable_regular_files_with_a_matching_record_are_trusted(tmp_path):
    f = tmp_path / "artifact.bin"
    f.write_bytes(b"built")
    os.chmod(f, 0o644)
    cache.record(f)
    assert cache.verified(f)
    with cache.trusted(f) as p:  # the descriptor that was checked, as a path a loader can open
        assert p.startswith("/proc/self/fd/") and open(p, "rb").read() == b"built"
    os.chmod(f, 0o666)  # writable by others: anyone could have changed it after the record
    assert not cache.verified(f)
    os.chmod(f, 0o644)
    rec = tmp_path / "artifact.bin.sha256"
    os.chmod(rec, 0o666)  # the record itself is checked the same way
    assert not cache.verified(f)
    os.chmod(rec, 0o600)
    assert cache.verified(f)
    if os.getuid() == 0:  # only root can give a file away
        os.chown(f, 12345, -1)
        assert not cache.verified(f)
        os.chown(f, 0, -1)
    link = tmp_path / "link.bin"
    link.symlink_to(f)
    (tmp_path / "link.bin.sha256").write_text(rec.read_text())
    assert not cache.verified(link)  # a symlink is never followed


class Normalised(torch.nn.Module):
    def forward(self, y):  # a reduction, then its use: one intermediate buffer
        return (y / y.norm(dim=-1, keepdim=True),)


def _wrapper_source(path) -> str:
    with zipfile.ZipFile(path) as z:
        return next(z.read(n).decode() for n in z.namelist() if n.endswith("wrapper.cpp"))


@pytest.mark.slow
def test_a_static_build_stack_allocates_even_after_a_dynamic_one(private_cache):
    # Inductor chooses its C++ wrapper class once per process; aot._stack_allocating_wrapper
    # chooses it per build. A dynamic build first, then a static one, in this process: the static
    # one's intermediates are stack arrays (ArrayRefTensor), the dynamic one's are pool tensors
    x = torch.tensor([[3.0, 4.0]], dtype=torch.float64)
    dyn = aot.compiled(Normalised(), (x.expand(3, 2),), [True], "kd", "tiny dynamic")
    static = aot.compiled(Normalised(), (x,), [True], "ks", "tiny static", static=True)
    src = {k: _wrapper_source(aot.cache_dir() / f"tiny_{k}-k{k[0]}.pt2") for k in ("dynamic", "static")}
    assert "ArrayRefTensor" in src["static"] and "alloc_from_pool" not in src["static"]
    assert "ArrayRefTensor" not in src["dynamic"]
    expected = torch.tensor([[0.6, 0.8]], dtype=torch.float64)  # (3, 4) / 5
    for runner in (dyn, static):
        torch.testing.assert_close(runner.run(x)[0], expected, rtol=1e-15, atol=0)


class Gated(torch.nn.Module):
    def forward(self, y, flag):  # an update only where some vehicle's flag is set (the EKF's, reduced)
        def update(y, flag):
            return (torch.where(flag > 0, y * 2.0 + 1.0, y),)

        def keep(y, flag):
            return (y.clone(),)

        return torch.ops.higher_order.cond((flag > 0).any(), update, keep, (y, flag))


@pytest.mark.slow
def test_a_graph_with_a_branch_builds_for_one_vehicle_and_for_a_batch(private_cache):
    # torch 2.13 compiles a cond neither in a stack-allocating (one-vehicle) wrapper nor with memory
    # planning: one vehicle evaluates both branches and selects (aot._BothWays, still stack arrays), a
    # batch-last build keeps the branch and allocates each buffer (aot.BRANCH_CONFIGS); either way every
    # outcome is the eager one (the arithmetic is exact: y * 2 + 1 of small integers)
    y = torch.arange(32.0, dtype=torch.float64).reshape(16, 2)
    flag = torch.zeros(16, 1, dtype=torch.float64)
    one = aot.compiled(Gated(), (y[:1], flag[:1]), [True, True], "g1", "gated static", static=True)
    many = aot.compiled(Gated(), (y, flag), [True, True], "g16", "gated batch", batch_last=True)
    src = {k: _wrapper_source(aot.cache_dir() / f"gated_{k}-g{n}.pt2") for k, n in (("static", 1), ("batch", 16))}
    assert "ArrayRefTensor" in src["static"] and "true_graph" not in src["static"]  # no branch left
    assert "true_graph" in src["batch"] and "alloc_from_pool" not in src["batch"] and many.batch_last
    for flags in ([], [0], [3, 7]):
        f = flag.clone()
        f[flags] = 1.0
        expected = Gated()(y, f)[0]
        torch.testing.assert_close(
            batchlast.to_last(expected), many.run(batchlast.to_last(y), batchlast.to_last(f))[0], rtol=0, atol=0
        )
        torch.testing.assert_close(one.run(y[:1], f[:1])[0], expected[:1], rtol=0, atol=0)
        assert torch.equal(expected[3], y[3] * 2 + 1 if 3 in flags else y[3])


def test_a_cache_writable_by_others_is_refused(private_cache):
    os.chmod(private_cache, 0o777)
    try:
        with pytest.raises(cache.CacheError, match=r"writable by group or others \(mode 0o777\).*QUADNN_CACHE"):
            aot.cache_dir()
    finally:
        os.chmod(private_cache, 0o700)
    assert aot.cache_dir().is_dir()  # private again: accepted


def test_a_symlinked_lock_file_does_not_truncate_its_target(tmp_path):
    precious = tmp_path / "precious.txt"
    precious.write_text("keep me")
    lock = tmp_path / "x.lock"
    lock.symlink_to(precious)
    with pytest.raises(OSError, match="symlink"):
        with locked(lock):
            pass
    assert precious.read_text() == "keep me"


@pytest.mark.slow
def test_a_tampered_fmu_in_the_cache_is_rebuilt_not_loaded(private_cache, fmu_path):
    from quadnn.plant import default_fmu_path, package_fmu_target

    # the session's FMU copied into the private cache and recorded, as a build there leaves it (one
    # build fewer: ~17 s); default_fmu_path then takes it as it is
    fmu = package_fmu_target(2)
    cache.private_dir(*fmu.parent.relative_to(cache.cache_root()).parts)
    fmu.write_bytes(fmu_path.read_bytes())
    cache.record(fmu)
    built = fmu.stat().st_mtime_ns
    assert default_fmu_path() == fmu and cache.verified(fmu) and fmu.stat().st_mtime_ns == built
    fmu.write_bytes(fmu.read_bytes()[:-10] + b"0123456789")
    assert not cache.verified(fmu)
    assert default_fmu_path() == fmu and cache.verified(fmu)  # rebuilt before anything loads it


@pytest.mark.skipif(platform.machine() != "x86_64" or os.name != "posix", reason="address layout of x86-64 Linux")
def test_the_fmi_memory_callbacks_return_full_pointers(plant):
    # calloc through a default (int) restype would cut the address to 32 bits; heap addresses on
    # x86-64 Linux lie above 4 GiB, so a truncated pointer is detectably wrong (and would crash)
    cb = plant._callbacks
    p = cb.allocateMemory(16, 8)
    assert p is not None and p > 2**32
    ctypes.memmove(p, b"0123456789abcdef" * 8, 128)  # the whole block is ours to write
    assert ctypes.string_at(p, 16) == b"0123456789abcdef"
    cb.freeMemory(p)


def test_batch_plant_construction_failure_reports_the_fmu_message_and_cleans_up(fmu_path, monkeypatch):
    import quadnn.plant as qp

    made = []
    real = qp.extract

    def recording_extract(path):
        made.append(real(path))
        return made[-1]

    monkeypatch.setattr(qp, "extract", recording_extract)
    with pytest.raises(qp.PlantError, match=r"\bm\b"):
        qp.BatchPlant(3, fmu_path=fmu_path, params={"m": -1.0})
    assert made and not any(os.path.exists(d) for d in made)  # the unpacked FMU is gone


def test_a_kept_library_descriptor_is_never_reused_under_another_librarys_name(tmp_path):
    # dlopen knows a library by the name it was opened under: with the descriptor closed, the next
    # file got the same /proc/self/fd/N and dlopen handed back the first library (the native loop's
    # "symbol not found" fallback); kept, every library has its own name for the life of the process
    paths = []
    for name in ("first.so", "second.so"):
        f = tmp_path / name
        f.write_bytes(name.encode())
        cache.record(f)
        with cache.trusted(f, keep=True) as p:
            paths.append(p)
    assert paths[0] != paths[1]
    assert [open(p, "rb").read() for p in paths] == [b"first.so", b"second.so"]  # still open, each its own
