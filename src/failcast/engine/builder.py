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
import fcntl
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
from dataclasses import dataclass
from pathlib import Path

from failcast import REPO_ROOT
from failcast.atomic import write_text
from failcast.engine.launch import launch

ENGINE_DIR = REPO_ROOT / "engine"
PACKAGE_DIR = ENGINE_DIR / "BONDGRAN"
MAKEFILE = ENGINE_DIR / "Makefile.failcast"
CACHE_DIR = Path(os.environ.get("FAILCAST_CACHE", REPO_ROOT / ".cache")) / "engine"
SOURCE_TARBALL = "liggghts_3.8.0+repack1.orig.tar.xz"
SOURCE_TOP = "LIGGGHTS-PUBLIC-3.8.0"
BUILD_PACKAGES = ["g++", "make", "xz-utils", "dpkg-dev", "libopenmpi-dev", "openmpi-bin"]
APT_LOCK_TIMEOUT = 900  # s: another job may hold the apt lock
DEB_SRC_LIST = Path("/etc/apt/sources.list.d/failcast-deb-src.sources")
# CPU flags of the x86-64-v3 level (AVX2 and FMA among them); /proc/cpuinfo
# calls LZCNT "abm"
X86_64_V3_FLAGS = {"avx", "avx2", "bmi1", "bmi2", "f16c", "fma", "abm", "movbe", "xsave",
                   "sse4_1", "sse4_2", "ssse3", "popcnt", "cx16"}
# and those the x86-64-v4 level adds (AVX-512)
X86_64_V4_FLAGS = X86_64_V3_FLAGS | {"avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl"}


class EngineError(RuntimeError):
    """The engine could not be built, or a run of it failed."""


@dataclass(frozen=True)
class SourcePatch:
    """One textual edit of the LIGGGHTS source: ``old`` must occur ``count`` times."""

    path: str
    old: str
    new: str
    why: str
    count: int = 1


# Each edit is checked to apply exactly as often as stated, so a different
# upstream tarball fails loudly instead of building something unexpected.
SOURCE_PATCHES = [
    SourcePatch(
        "src/utils.h",
        "return static_cast< std::ostringstream & >(( std::ostringstream() << std::dec << a ) ).str();",
        "std::ostringstream out; out << std::dec << a; return out.str();",
        "GCC 12 rejects binding a temporary ostringstream to a non-const reference",
    ),
    SourcePatch(
        "src/finish.cpp",
        "if (neighbor->lists[m]->numneigh > 0) {",
        "if (neighbor->lists[m]->numneigh != NULL) {",
        "GCC 12 rejects ordering a pointer against 0",
    ),
    SourcePatch(
        "src/neigh_bond.cpp",
        "bondlist[nbondlist][3] = 0; ",
        "bondlist[nbondlist][3] = m; // slot of the bond in atom i's list (BONDGRAN)",
        "bond/gran keeps bond history per atom slot; the bond list names the slot",
        count=2,
    ),
    SourcePatch(
        "src/neigh_bond.cpp",
        "    for (m = 0; m < num_bond[i]; m++) {\n      atom1 = atom->map(bond_atom[i][m]);",
        "    for (m = 0; m < num_bond[i]; m++) {\n"
        "      if (bond_type[i][m] <= 0) continue; // switched off (BONDGRAN: broken)\n"
        "      atom1 = atom->map(bond_atom[i][m]);",
        "a broken bond leaves the bond list at once, not only after the next run's init",
    ),
    SourcePatch(
        "src/neigh_bond.cpp",
        'memory->grow(bondlist,maxbond,3,"neighbor:bondlist");',
        'memory->grow(bondlist,maxbond,4,"neighbor:bondlist");',
        "bond_partial grew the 4-column bond list with 3 columns (a buffer overrun)",
    ),
    # BONDGRAN: particles joined by an intact bond interact through the bond
    # only.  The lists with contact history (the ones newton off builds) put
    # such pairs after each atom's contact candidates, beyond numneigh, so
    # that a break lets its pair touch without a rebuild (bond_gran_history.h).
    # The bond lookup comes after the distance test, so that it is made for
    # the few pairs in reach, not every pair of the stencil.
    SourcePatch(
        "src/neigh_gran.cpp",
        "if (rsq <= cutsq) {",
        "if (rsq <= cutsq && !bondgran_tail.hold(atom,i,j)) {",
        "keep intactly bonded pairs apart from the contact candidates",
        count=3,
    ),
    SourcePatch(
        "src/neigh_gran.cpp",
        "    numneigh[i] = n;\n    ipage->vgot(n);\n    if (ipage->status())\n"
        "      error->one(FLERR,\"Neighbor list overflow, boost neigh_modify one\");\n"
        "    if (fix_history",
        "    numneigh[i] = n;\n"
        "    bondgran_tail.append(neighptr,n,contact_flag_ptr,contact_hist_ptr,nn,dnum);\n"
        "    ipage->vgot(n);\n    if (ipage->status())\n"
        "      error->one(FLERR,\"Neighbor list overflow, boost neigh_modify one\");\n"
        "    if (fix_history",
        "the intactly bonded pairs follow the contact candidates, beyond numneigh",
        count=3,
    ),
    SourcePatch(
        "src/irregular.cpp",
        "#define BUFEXTRA 1000",
        "#define BUFEXTRA (1000 + comm->maxexchange_atom) // room for the largest atom (BONDGRAN)",
        "atoms with many bonds outgrow the fixed room for one atom's record when they migrate",
    ),
    # The platens touch few particles, but every step marks each local
    # particle's mesh contacts, and zeroes whole pages of flags for them.
    SourcePatch(
        "src/fix_contact_history_mesh.cpp",
        "    keeppage_[0]->reset(true);\n    intersectpage_[0]->reset(false);\n\n"
        "    for(int i = 0; i < nlocal; i++)\n    {\n"
        "      const int nneighs = fix_nneighs_->get_vector_atom_int(i);\n"
        "      keepflag_[i] = keeppage_[0]->get(nneighs);\n"
        "      intersectflag_[i] = intersectpage_[0]->get(nneighs);\n"
        "      if (!keepflag_[i] || !intersectflag_[i])\n"
        "        error->one(FLERR,\"mesh contact history overflow, boost neigh_modify one\");\n"
        "    }\n",
        "    keeppage_[0]->reset(false);\n    intersectpage_[0]->reset(false);\n\n"
        "    for(int i = 0; i < nlocal; i++)\n    {\n"
        "      const int nneighs = fix_nneighs_->get_vector_atom_int(i);\n"
        "      if (nneighs == 0) continue; // no flag of it is ever read (BONDGRAN)\n"
        "      keepflag_[i] = keeppage_[0]->get(nneighs);\n"
        "      intersectflag_[i] = intersectpage_[0]->get(nneighs);\n"
        "      if (!keepflag_[i] || !intersectflag_[i])\n"
        "        error->one(FLERR,\"mesh contact history overflow, boost neigh_modify one\");\n"
        "      memset(keepflag_[i],0,nneighs*sizeof(bool));\n"
        "    }\n",
        "mark the mesh contacts of the particles near a mesh only, zeroing just their flags",
    ),
    SourcePatch(
        "src/neigh_gran.cpp",
        '#include "neighbor.h"',
        '#include "neighbor.h"\n#include "bond_gran_history.h"\n'
        'static LAMMPS_NS::BondGranBondedTail bondgran_tail;',
        "the bonded pairs of the atom whose neighbors are being listed",
    ),
]

# Files that need VTK but lack the LAMMPS_VTK guard their siblings have: the
# build (without VTK) wraps each whole file in that guard.
VTK_ONLY_FILES = ["src/dump_mesh_vtk.h", "src/dump_mesh_vtk.cpp"]


def _sha256_of(paths: list[Path]) -> str:
    digest = hashlib.sha256()
    for path in paths:
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()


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
    flags = next((line.split(":", 1)[1].split() for line in cpuinfo.splitlines()
                  if line.startswith("flags")), [])
    if X86_64_V4_FLAGS <= set(flags):
        return "x86-64-v4"
    return "x86-64-v3" if X86_64_V3_FLAGS <= set(flags) else "x86-64"


def package_files() -> list[Path]:
    """BONDGRAN's files that go into LIGGGHTS' src/: its sources, and the list of
    contact-model combinations it adds to those LIGGGHTS compiles."""
    return sorted(PACKAGE_DIR.glob("*.[ch]*")) + [PACKAGE_DIR / "style_contact_model_user.whitelist"]


def build_key() -> str:
    """Hash of everything the binary depends on (sources, Makefile, edits, CPU level)."""
    inputs = package_files() + [MAKEFILE]
    digest = hashlib.sha256(_sha256_of(inputs).encode())
    digest.update(SOURCE_TARBALL.encode())
    digest.update(instruction_set().encode())
    for patch in SOURCE_PATCHES:
        digest.update(repr((patch.path, patch.old, patch.new, patch.count)).encode())
    digest.update(repr(VTK_ONLY_FILES).encode())
    return digest.hexdigest()[:16]


def binary_path(key: str | None = None) -> Path:
    """Where the binary of build ``key`` (by default the current sources') lives, built or not."""
    return CACHE_DIR / (key or build_key()) / "liggghts"


def _run(cmd: list[str], log: Path | None = None, cwd: Path | None = None) -> None:
    if log is None:
        result = subprocess.run(cmd, cwd=cwd)
    else:
        with open(log, "ab") as handle:
            result = subprocess.run(cmd, cwd=cwd, stdout=handle, stderr=subprocess.STDOUT)
    if result.returncode != 0:
        where = f"; see {log}" if log else ""
        raise EngineError(f"command failed ({result.returncode}): {' '.join(cmd)}{where}")


def apt_get(*arguments: str) -> list[str]:
    """An unattended apt-get command line that waits for a package lock another job holds."""
    return ["env", "DEBIAN_FRONTEND=noninteractive", "apt-get", "-o",
            f"DPkg::Lock::Timeout={APT_LOCK_TIMEOUT}", *arguments]


def install_debian_packages(packages: list[str], log: Path,
                            present: Callable[[], bool] | None = None) -> None:
    """Install Debian packages with apt-get (the project's one place that does).

    Parameters
    ----------
    packages : list of str
        Debian package names.
    log : Path
        apt-get's output is appended here; an error names it.
    present : callable, optional
        Says whether what the packages provide is there.  Jobs of one workflow
        may ask for the same packages at once: one installs while the others
        wait on a lock, then skip the install when ``present()`` is true.

    Raises
    ------
    EngineError
        Not root, no apt-get, or apt-get failed (the message names ``log``).
    """
    if os.geteuid() != 0 or shutil.which("apt-get") is None:
        raise EngineError(f"installing needs root and apt-get; install: {' '.join(packages)}")
    Path(log).parent.mkdir(parents=True, exist_ok=True)
    with open(Path(tempfile.gettempdir()) / "failcast-apt-install.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        if present is not None and present():
            return
        _run(apt_get("update", "-q"), log)
        _run(apt_get("install", "-y", "-q", *packages), log)


def ensure_build_dependencies(log: Path) -> None:
    """Install the compiler, MPI and apt source tools on Debian if missing."""
    tools = ("mpic++", "make", "xz", "dpkg-source")

    def present() -> bool:
        return all(shutil.which(tool) is not None for tool in tools)

    if not present():
        install_debian_packages(BUILD_PACKAGES, log, present)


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
    _ensure_deb_src_entry()
    _run(apt_get("update", "-q"), log)
    # apt-get source also asks for the Debian patch tarball, which the archive
    # no longer serves, and then exits non-zero: only the orig tarball matters.
    with open(log, "ab") as handle:
        subprocess.run(apt_get("source", "--download-only", "liggghts"), cwd=source_dir,
                       stdout=handle, stderr=subprocess.STDOUT)
    if not tarball.exists():
        raise EngineError(f"apt-get source did not deliver {SOURCE_TARBALL}; see {log}")
    return tarball


def apply_source_patches(tree: Path) -> None:
    for patch in SOURCE_PATCHES:
        target = tree / patch.path
        text = target.read_text()
        found = text.count(patch.old)
        if found != patch.count:
            raise EngineError(f"{patch.path}: expected {patch.count} x {patch.old!r}, found {found}")
        target.write_text(text.replace(patch.old, patch.new))
    for name in VTK_ONLY_FILES:
        target = tree / name
        target.write_text(f"#ifdef LAMMPS_VTK\n{target.read_text()}\n#endif // LAMMPS_VTK\n")


def project_commit() -> str:
    try:
        out = subprocess.run(["git", "-C", str(REPO_ROOT), "describe", "--always", "--dirty"],
                             capture_output=True, text=True, check=True)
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
        f"LIGGGHTS-PUBLIC+failcast-BONDGRAN-project-{project_commit()}-build-{build_key()}\n")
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
    started = time.perf_counter()
    _run(["make", f"-j{jobs or os.cpu_count() or 1}", "failcast", f"MARCH={march}"], log, cwd=src)
    seconds = time.perf_counter() - started
    settings_stamp.write_text(compile_settings)
    target.parent.mkdir(parents=True, exist_ok=True)
    record = {"compile_seconds": round(seconds, 1), "jobs": jobs or os.cpu_count(),
              "march": march, "project_commit": project_commit(), "key": build_key()}
    (target.parent / "build.json").write_text(json.dumps(record, indent=2) + "\n")
    staged = target.with_suffix(".partial")
    shutil.copy2(src / "lmp_failcast", staged)
    staged.replace(target)  # atomic: a half-copied binary never has the final name
    return target


def version(binary: Path) -> str:
    """The binary's version line (it names the project commit it was built from)."""
    command, env = launch(["stdbuf", "-o0", str(binary), "-log", "none", "-echo", "none"])
    result = subprocess.run(command, env=env, input="", capture_output=True, text=True,
                            errors="replace")
    for line in result.stdout.splitlines():
        if line.startswith("LIGGGHTS ("):
            return line.strip()
    raise EngineError(f"{binary} printed no version line")


def write_record(path: Path | str, jobs: int | None = None) -> None:
    """Build (or find) the engine and record which build it is, atomically.

    The record names the build key, not the binary's path: the path is
    resolved from the key when the record is read (``runner.binary_from_record``),
    so a moved or emptied cache is mended by ``failcast-engine build`` alone.
    """
    binary = build(jobs=jobs)
    record = {"key": build_key(), "version": version(binary)}
    write_text(Path(path), json.dumps(record, indent=2) + "\n")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="failcast-engine", description=__doc__.split("\n")[0])
    sub = parser.add_subparsers(dest="command", required=True)
    build_cmd = sub.add_parser("build", help="build LIGGGHTS with BONDGRAN (cached)")
    build_cmd.add_argument("--jobs", type=int, default=None)
    build_cmd.add_argument("--force", action="store_true", help="rebuild even if cached")
    sub.add_parser("path", help="print where the binary for the current sources lives")
    args = parser.parse_args(argv)
    try:
        if args.command == "build":
            print(build(args.jobs, args.force))
        else:
            print(binary_path())
    except EngineError as error:
        print(f"failcast-engine: {error}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
