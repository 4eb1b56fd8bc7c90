"""Build the project's LIGGGHTS.

The engine is LIGGGHTS-PUBLIC 3.8.0 from Debian's source package, mended so
that GCC 12 compiles it, with the project's BONDGRAN package (``engine/BONDGRAN``)
added.  The binary lands in ``.cache/engine/<key>/`` where ``key`` hashes every
input of the build, so it is built once and reused until a source changes.

Command line: ``failcast-engine build`` (prints the binary's path) and
``failcast-engine path``.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from failcast import REPO_ROOT, __version__
from failcast.apt import AptError, apt_get, install_debian_packages
from failcast.atomic import write_text
from failcast.digests import sources_digest
from failcast.engine.launch import launched

ENGINE_DIR = REPO_ROOT / "engine"
PACKAGE_DIR = ENGINE_DIR / "BONDGRAN"
MAKEFILE = ENGINE_DIR / "Makefile.failcast"
# the edits of the LIGGGHTS source, each with why at its top, applied in name order
PATCH_DIR = ENGINE_DIR / "patches"
CACHE_DIR = Path(os.environ.get("FAILCAST_CACHE", REPO_ROOT / ".cache")) / "engine"
SOURCE_TARBALL = "liggghts_3.8.0+repack1.orig.tar.xz"
SOURCE_TOP = "LIGGGHTS-PUBLIC-3.8.0"
BUILD_PACKAGES = ["g++", "make", "patch", "xz-utils", "dpkg-dev", "libopenmpi-dev", "openmpi-bin"]
DEB_SRC_LIST = Path("/etc/apt/sources.list.d/failcast-deb-src.sources")
# CPU flags of the x86-64-v3 level (AVX2 and FMA among them); /proc/cpuinfo
# calls LZCNT "abm"
X86_64_V3_FLAGS = {
    "avx",
    "avx2",
    "bmi1",
    "bmi2",
    "f16c",
    "fma",
    "abm",
    "movbe",
    "xsave",
    "sse4_1",
    "sse4_2",
    "ssse3",
    "popcnt",
    "cx16",
}
# and those the x86-64-v4 level adds (AVX-512)
X86_64_V4_FLAGS = X86_64_V3_FLAGS | {"avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl"}


class EngineError(RuntimeError):
    """The engine could not be built, or a run of it failed."""


def instruction_set() -> str:
    """The ``-march`` level the engine is compiled for.

    The highest of x86-64-v4 (AVX-512: the bond loop runs up to 1.4x faster),
    x86-64-v3 (AVX2, FMA) and the x86-64 baseline that this CPU has.  A named
    level, never ``native``: every machine of one level runs the same
    instructions and so gets bitwise the same results.  ``FAILCAST_ENGINE_MARCH``
    overrides the choice, e.g. for a cluster whose compute nodes are older than
    the node that builds.
    """
    chosen = os.environ.get("FAILCAST_ENGINE_MARCH")
    if chosen:
        return chosen
    try:
        cpuinfo = Path("/proc/cpuinfo").read_text()
    except OSError:
        return "x86-64"
    flags = next(
        (
            line.split(":", 1)[1].split()
            for line in cpuinfo.splitlines()
            if line.startswith("flags")
        ),
        [],
    )
    if X86_64_V4_FLAGS <= set(flags):
        return "x86-64-v4"
    return "x86-64-v3" if X86_64_V3_FLAGS <= set(flags) else "x86-64"


def package_files() -> list[Path]:
    """BONDGRAN's files that go into LIGGGHTS' src/: its sources, and the list of
    contact-model combinations it adds to those LIGGGHTS compiles."""
    return sorted(PACKAGE_DIR.glob("*.[ch]*")) + [
        PACKAGE_DIR / "style_contact_model_user.whitelist"
    ]


def source_patches() -> list[Path]:
    """The LIGGGHTS source edits (``engine/patches/*.patch``), in the order they apply."""
    return sorted(PATCH_DIR.glob("*.patch"))


def build_key() -> str:
    """Hash of everything the binary depends on (sources, Makefile, edits, CPU level)."""
    inputs = package_files() + [MAKEFILE] + source_patches()
    digest = hashlib.sha256(sources_digest(inputs).encode())
    digest.update(SOURCE_TARBALL.encode())
    digest.update(instruction_set().encode())
    digest.update(__version__.encode())  # the version line names it
    return digest.hexdigest()[:16]


def binary_path(key: str | None = None) -> Path:
    """Where the binary of build ``key`` (by default the current sources') lives, built or not."""
    return CACHE_DIR / (key or build_key()) / "liggghts"


# seconds between the lines a long build step prints, so a terminal never sits silent
HEARTBEAT = 30.0
# a full build's compile on 2 cores, as measured (docs/performance.md, "The engine")
USUAL_BUILD = "4-10 min on 2 cores"


def say(line: str) -> None:
    """One line of what the build is doing, on standard error (a job's log, or the terminal)."""
    print(f"failcast-engine: {line}", file=sys.stderr, flush=True)


def _run(
    cmd: list[str],
    log: Path | None = None,
    cwd: Path | None = None,
    heartbeat: Callable[[float], str] | None = None,
) -> None:
    """Run ``cmd`` (its output appended to ``log``); with ``heartbeat``, print what it
    returns for the seconds elapsed every ``HEARTBEAT`` seconds while it runs."""
    with open(log, "ab") if log else open(os.devnull, "wb") as handle:
        process = subprocess.Popen(
            cmd, cwd=cwd, stdout=handle if log else None, stderr=subprocess.STDOUT if log else None
        )
        started = time.perf_counter()
        while True:
            try:
                returncode = process.wait(timeout=HEARTBEAT)
                break
            except subprocess.TimeoutExpired:
                if heartbeat is not None:
                    say(heartbeat(time.perf_counter() - started))
    if returncode != 0:
        where = f"; see {log}" if log else ""
        raise EngineError(f"command failed ({returncode}): {' '.join(cmd)}{where}")


def ensure_build_dependencies(log: Path) -> None:
    """Install the compiler, MPI and apt source tools on Debian if missing."""
    tools = ("mpic++", "make", "patch", "xz", "dpkg-source")

    def present() -> bool:
        return all(shutil.which(tool) is not None for tool in tools) and _mpi_header_present()

    if present():
        return
    say(f"installing the compiler and Open MPI with apt-get (about a minute; log: {log})")
    try:
        install_debian_packages(BUILD_PACKAGES, log, present)
    except AptError as error:
        raise EngineError(f"the engine's build tools could not be installed: {error}") from None


def _mpi_header_present() -> bool:
    """Whether mpic++ finds mpi.h: Debian's openmpi-bin (which ESyS-Particle pulls
    in) provides the mpic++ wrapper without the headers of libopenmpi-dev."""
    try:
        shown = subprocess.run(
            ["mpic++", "--showme:incdirs"], capture_output=True, text=True, check=True
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return False
    return any((Path(folder) / "mpi.h").exists() for folder in shown.split())


def _ensure_deb_src_entry() -> None:
    """Add a deb-src twin of the machine's Debian entries (apt-get source needs it)."""
    listing = Path("/etc/apt/sources.list.d/debian.sources")
    if DEB_SRC_LIST.exists() or not listing.exists():
        return
    stanzas = [s for s in listing.read_text().split("\n\n") if "Types: deb" in s]
    src = "\n\n".join(s.replace("Types: deb", "Types: deb-src", 1) for s in stanzas)
    DEB_SRC_LIST.write_text(src.strip() + "\n")


def fetch_source(log: Path) -> Path:
    """Debian's LIGGGHTS orig tarball, downloaded once into the cache."""
    source_dir = CACHE_DIR / "source"
    tarball = source_dir / SOURCE_TARBALL
    if tarball.exists():
        return tarball
    source_dir.mkdir(parents=True, exist_ok=True)
    say(f"downloading Debian's LIGGGHTS source with apt-get source (log: {log})")
    _ensure_deb_src_entry()
    _run(apt_get("update", "-q"), log)
    # apt-get source also asks for the Debian patch tarball, which the archive
    # no longer serves, and then exits non-zero: only the orig tarball matters.
    with open(log, "ab") as handle:
        subprocess.run(
            apt_get("source", "--download-only", "liggghts"),
            cwd=source_dir,
            stdout=handle,
            stderr=subprocess.STDOUT,
        )
    if not tarball.exists():
        raise EngineError(f"apt-get source did not deliver {SOURCE_TARBALL}; see {log}")
    return tarball


def apply_source_patches(tree: Path) -> None:
    """Apply every source patch to ``tree``, each checked with a dry run first: a
    patch that does not apply exactly (another upstream tarball) stops the build."""
    for patch in source_patches():
        for dry_run in (["--dry-run"], []):
            result = subprocess.run(
                [
                    "patch",
                    "-p1",
                    "--forward",
                    "--batch",
                    "--fuzz=0",
                    *dry_run,
                    "-d",
                    str(tree),
                    "-i",
                    str(patch),
                ],
                capture_output=True,
                text=True,
            )
            if result.returncode != 0:
                raise EngineError(
                    f"{patch.name} does not apply to the LIGGGHTS source: "
                    f"{(result.stdout + result.stderr).strip()[-500:]}"
                )


def project_commit() -> str:
    try:
        out = subprocess.run(
            ["git", "-C", str(REPO_ROOT), "describe", "--always", "--dirty"],
            capture_output=True,
            text=True,
            check=True,
        )
        return out.stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _prepared_tree(tarball: Path, scratch: Path) -> Path:
    """A fresh, patched source tree with the MOLECULE and BONDGRAN packages in src/."""
    with tarfile.open(tarball) as archive:
        archive.extractall(scratch, filter="data")
    tree = scratch / SOURCE_TOP
    apply_source_patches(tree)
    src = tree / "src"
    # what `make yes-molecule` does: BONDGRAN's atom style derives from MOLECULE's
    for source in list((src / "MOLECULE").glob("*.[ch]*")) + package_files():
        shutil.copy2(source, src / source.name)
    shutil.copy2(MAKEFILE, src / "MAKE" / MAKEFILE.name)
    # one word: restart files parse the version as "Version NAME MAJOR.MINOR..."
    (src / "version_liggghts_branch.txt").write_text(
        f"LIGGGHTS-PUBLIC+failcast-{__version__}-BONDGRAN-project-{project_commit()}-build-{build_key()}\n"
    )
    return tree


def _sync_tree(fresh: Path, work: Path) -> None:
    """Make ``work`` hold ``fresh``'s files, touching only those that differ,
    so make recompiles just what changed since the last build."""
    for source in fresh.rglob("*"):
        if source.is_dir():
            continue
        target = work / source.relative_to(fresh)
        if target.exists() and target.read_bytes() == source.read_bytes():
            continue
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(source, target)
    generated = ("style_", "version_liggghts.h", "lmpinstalledpkgs")
    removed = []
    for stale in (work / "src").glob("*.[ch]*"):
        if not (fresh / "src" / stale.name).exists() and not stale.name.startswith(generated):
            stale.unlink()
            removed.append(stale.name)
    # make's dependency files naming a removed header would stop the build
    for depends in (work / "src").glob("Obj_*/*.d"):
        if any(name in depends.read_text(errors="replace") for name in removed):
            depends.unlink()


def build(jobs: int | None = None, force: bool = False) -> Path:
    """Build the engine unless the binary for the current sources exists."""
    target = binary_path()
    if target.exists() and not force:
        return target
    CACHE_DIR.mkdir(parents=True, exist_ok=True)
    log = CACHE_DIR / f"build-{build_key()}.log"
    log.unlink(missing_ok=True)
    say(
        f"building LIGGGHTS with BONDGRAN (build {build_key()}) into {target.parent}; "
        f"a full build takes {USUAL_BUILD}; log: {log}"
    )
    ensure_build_dependencies(log)
    tarball = fetch_source(log)
    work = CACHE_DIR / "work"
    with tempfile.TemporaryDirectory(dir=CACHE_DIR, prefix="fresh-") as scratch:
        _sync_tree(_prepared_tree(tarball, Path(scratch)), work)
    src = work / "src"
    # make tracks sources, not flags: objects made with other flags are stale
    march = instruction_set()
    compile_settings = f"{MAKEFILE.read_text()}\nMARCH={march}\n"
    objects = src / "Obj_failcast"
    settings_stamp = work / "compile-settings.txt"
    if not settings_stamp.exists() or settings_stamp.read_text() != compile_settings:
        shutil.rmtree(objects, ignore_errors=True)
    sources = len(list(src.glob("*.cpp")))
    say(
        f"compiling {sources} source files at {march} (objects kept from earlier builds are reused)"
    )

    begun = time.time()

    def compiled(elapsed: float) -> str:
        fresh = sum(1 for o in objects.glob("*.o") if o.stat().st_mtime >= begun)
        return (
            f"compiling: {fresh} objects made after {elapsed / 60:.1f} min, of {sources} "
            f"sources (unchanged objects are kept; log: {log})"
        )

    started = time.perf_counter()
    _run(
        ["make", f"-j{jobs or os.cpu_count() or 1}", "failcast", f"MARCH={march}"],
        log,
        cwd=src,
        heartbeat=compiled,
    )
    seconds = time.perf_counter() - started
    say(f"compiled in {seconds / 60:.1f} min: {target}")
    settings_stamp.write_text(compile_settings)
    target.parent.mkdir(parents=True, exist_ok=True)
    record = {
        "compile_seconds": round(seconds, 1),
        "jobs": jobs or os.cpu_count(),
        "march": march,
        "project_commit": project_commit(),
        "key": build_key(),
    }
    (target.parent / "build.json").write_text(json.dumps(record, indent=2) + "\n")
    staged = target.with_suffix(".partial")
    shutil.copy2(src / "lmp_failcast", staged)
    staged.replace(target)  # atomic: a half-copied binary never has the final name
    return target


def version(binary: Path) -> str:
    """The binary's version line (it names the project commit it was built from)."""
    engine = ["stdbuf", "-o0", str(binary), "-log", "none", "-echo", "none"]
    with launched(engine) as (command, env):
        result = subprocess.run(
            command, env=env, input="", capture_output=True, text=True, errors="replace"
        )
    for line in result.stdout.splitlines():
        if line.startswith("LIGGGHTS ("):
            return line.strip()
    raise EngineError(f"{binary} printed no version line")


def write_record(path: Path | str, jobs: int | None = None) -> None:
    """Build (or find) the engine and record which build it is, atomically, saying
    what it does on standard error (``build`` says how the compile goes).

    The record names the build key, not the binary's path: the path is
    resolved from the key when the record is read (``runner.binary_from_record``),
    so a moved or emptied cache is mended by ``failcast-engine build`` alone.
    """
    cached = binary_path()
    if cached.exists():
        say(f"build {build_key()} found in the cache: {cached}")
    binary = build(jobs=jobs)
    record = {"key": build_key(), "version": version(binary)}
    write_text(Path(path), json.dumps(record, indent=2) + "\n")
    say(f"{record['version']}, recorded in {path}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="failcast-engine", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    build_cmd = sub.add_parser("build", help="build LIGGGHTS with BONDGRAN (cached)")
    build_cmd.add_argument("--jobs", type=int, default=None)
    build_cmd.add_argument("--force", action="store_true", help="rebuild even if cached")
    sub.add_parser("path", help="print where the binary for the current sources lives")
    args = parser.parse_args(argv)
    from failcast.startup import StartError, check_command_checkout  # it imports the engine

    try:
        check_command_checkout()
        if args.command == "build":
            print(build(args.jobs, args.force))
        else:
            print(binary_path())
    except (EngineError, StartError) as error:
        print(f"failcast-engine: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
