"""PEP 517 build backend of the Python package `sand`: `pip install .` runs CMake.

pyproject.toml names it (backend-path = ["python/build_backend"]). It needs nothing beyond the
standard library, CMake and what the CMake build needs (Debian's pybind11-dev, python3-dev):
no setuptools, no wheel, no scikit-build, so `pip install .` works offline, with or without
build isolation (`--no-build-isolation` is what README gives, for Debian's numpy at run time).

build_wheel configures the source tree in its own build folder with the Python module alone
(no tests, no benchmarks, no MPI, portable flags: no -march=native), builds the two module
targets (sand._sand and sand_recipe), installs CMake's `python` component (the package, its
stubs and the shipped recipe tables in sand/data/recipe) into a staging folder and zips that
into a wheel. The CMake install rules are the one description of what the package holds, so
a wheel and `cmake --install build --component python` install the same files.

Settings, as pip's `-C KEY=VALUE` (`--config-settings`) or environment variables:

  build-dir   SAND_PIP_BUILD_DIR   the backend's build folder (default: build-pip/<tag> in
                                   the source tree; kept, so a second install is incremental)
  reuse-build SAND_PIP_REUSE_BUILD an existing build folder, already configured and built
                                   (e.g. the usual `build`): its python component is packaged as
                                   it is, with no configure and no build (the ctest does this)
  jobs        SAND_PIP_JOBS        parallel compile jobs (default: CMAKE_BUILD_PARALLEL_LEVEL,
                                   else the number of CPUs)
  cmake-args  SAND_PIP_CMAKE_ARGS  more configure arguments, split like a shell line
                                   (e.g. "-DSAND_NATIVE=ON" for this CPU only)
"""
import base64
import hashlib
import io
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tarfile
import tempfile
import zipfile

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None

SOURCE = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
MODULE_TARGETS = ("sand_python", "sand_recipe_python")
CONFIGURE_ARGS = ("-DCMAKE_BUILD_TYPE=Release", "-DSAND_ENABLE_TESTING=OFF", "-DSAND_ENABLE_BENCHMARKS=OFF",
                  "-DSAND_ENABLE_MPI=OFF", "-DSAND_NATIVE=OFF", "-DSAND_ENABLE_PYTHON=ON")


class BuildError(Exception):
    """A build step failed; the message says which and what to do."""


# --- metadata --------------------------------------------------------------------------------

def _project():
    """The [project] table of pyproject.toml, with the version from CMakeLists.txt's project()."""
    path = os.path.join(SOURCE, "pyproject.toml")
    with open(path, "rb") as f:
        if tomllib is not None:
            project = tomllib.load(f).get("project", {})
        else:  # the few keys this backend reads, without a TOML parser
            text = f.read().decode()
            project = {k: v for k, v in re.findall(r'^(name|description|requires-python)\s*=\s*"([^"]*)"', text, re.M)}
            deps = re.search(r"^dependencies\s*=\s*\[([^\]]*)\]", text, re.M)
            project["dependencies"] = re.findall(r'"([^"]+)"', deps.group(1)) if deps else []
    with open(os.path.join(SOURCE, "CMakeLists.txt"), encoding="utf-8") as f:
        m = re.search(r"project\(\s*sand\s+VERSION\s+([0-9][0-9.]*)", f.read())
    if not m:
        raise BuildError("CMakeLists.txt: no project(sand VERSION x.y.z) to read the version from")
    project["version"] = m.group(1)
    return project


def _metadata(project):
    lines = ["Metadata-Version: 2.1", f"Name: {project['name']}", f"Version: {project['version']}"]
    if project.get("description"):
        lines.append(f"Summary: {project['description']}")
    if project.get("requires-python"):
        lines.append(f"Requires-Python: {project['requires-python']}")
    lines += [f"Requires-Dist: {d}" for d in project.get("dependencies", [])]
    readme = os.path.join(SOURCE, "README.md")
    body = ""
    if os.path.isfile(readme):
        lines.append("Description-Content-Type: text/markdown")
        with open(readme, encoding="utf-8") as f:
            body = "\n" + f.read()
    return "\n".join(lines) + "\n" + body


def _tag():
    """(python, abi, platform) of the running interpreter: the module is CPython-specific."""
    if sys.implementation.name != "cpython":
        raise BuildError(f"sand's module is built for CPython; this is {sys.implementation.name}")
    py = f"cp{sys.version_info.major}{sys.version_info.minor}"
    abi = py + ("d" if sysconfig.get_config_var("Py_DEBUG") else "")
    plat = re.sub(r"[^A-Za-z0-9]", "_", sysconfig.get_platform())
    return py, abi, plat


def _dist_info_name(project):
    return f"{project['name']}-{project['version']}.dist-info"


def _write_dist_info(directory, project):
    d = os.path.join(directory, _dist_info_name(project))
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "METADATA"), "w", encoding="utf-8") as f:
        f.write(_metadata(project))
    py, abi, plat = _tag()
    with open(os.path.join(d, "WHEEL"), "w", encoding="utf-8") as f:
        f.write(f"Wheel-Version: 1.0\nGenerator: sand_build (python/build_backend)\nRoot-Is-Purelib: false\n"
                f"Tag: {py}-{abi}-{plat}\n")
    return os.path.basename(d)


# --- settings and CMake ----------------------------------------------------------------------

def _setting(config_settings, key, env):
    v = (config_settings or {}).get(key)
    if isinstance(v, list):  # pip passes a list for a repeated -C key
        v = v[-1]
    return v if v not in (None, "") else os.environ.get(env) or None


def _run(cmd, what):
    print("sand_build:", " ".join(shlex.quote(c) for c in cmd), flush=True)
    r = subprocess.run(cmd, cwd=SOURCE)
    if r.returncode != 0:
        raise BuildError(f"{what} failed (exit {r.returncode}): {' '.join(cmd)}")


def _cmake():
    exe = shutil.which("cmake")
    if not exe:
        raise BuildError("cmake not found on PATH (apt-get install cmake, or ./scripts/install-deps)")
    return exe


def _cache(build_dir):
    """CMakeCache.txt as a dict NAME -> value."""
    path = os.path.join(build_dir, "CMakeCache.txt")
    if not os.path.isfile(path):
        return None
    out = {}
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            m = re.match(r"^([A-Za-z0-9_.+-]+):[A-Z_]+=(.*)$", line.rstrip("\n"))
            if m:
                out[m.group(1)] = m.group(2)
    return out


def _build(config_settings):
    """Configure and build (or reuse) a build folder; returns it."""
    cmake = _cmake()
    reuse = _setting(config_settings, "reuse-build", "SAND_PIP_REUSE_BUILD")
    if reuse:
        reuse = os.path.abspath(reuse)
        if _cache(reuse) is None:
            raise BuildError(f"reuse-build: {reuse} is not a configured CMake build folder (no CMakeCache.txt)")
        return reuse
    py, abi, _ = _tag()
    build_dir = os.path.abspath(_setting(config_settings, "build-dir", "SAND_PIP_BUILD_DIR")
                                or os.path.join(SOURCE, "build-pip", abi))
    extra = shlex.split(_setting(config_settings, "cmake-args", "SAND_PIP_CMAKE_ARGS") or "")
    _run([cmake, "-S", SOURCE, "-B", build_dir, *CONFIGURE_ARGS, f"-DPython3_EXECUTABLE={sys.executable}", *extra],
         "CMake configure")
    if not os.path.isdir(os.path.join(build_dir, "python", "CMakeFiles", "sand_python.dir")):
        raise BuildError("the configure left the Python module out: pybind11 or the Python development files are "
                         "missing (apt-get install pybind11-dev python3-dev; see the configure's warning above)")
    jobs = _setting(config_settings, "jobs", "SAND_PIP_JOBS") or os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") \
        or str(os.cpu_count() or 1)
    _run([cmake, "--build", build_dir, "--parallel", str(int(jobs)), "--target", *MODULE_TARGETS], "CMake build")
    return build_dir


def _stage(build_dir, staging):
    """Installs the python component into staging; returns the folder that holds the package."""
    _run([_cmake(), "--install", build_dir, "--component", "python", "--prefix", staging], "CMake install")
    site = (_cache(build_dir) or {}).get("SAND_PYTHON_INSTALL_DIR")
    root = os.path.join(staging, site) if site else None
    if not root or not os.path.isfile(os.path.join(root, "sand", "__init__.py")):
        raise BuildError(f"CMake's install of {build_dir} holds no sand/__init__.py under SAND_PYTHON_INSTALL_DIR "
                         f"({site!r})")
    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    modules = [n for n in os.listdir(os.path.join(root, "sand")) if n.startswith("_sand.") and n.endswith(".so")]
    if modules != ["_sand" + suffix]:
        raise BuildError(f"{build_dir} holds the module {modules} but this interpreter ({sys.executable}) imports "
                         f"_sand{suffix}: that build is for another Python; build for this one (no reuse-build)")
    return root


# --- the hooks (PEP 517) -----------------------------------------------------------------------

def get_requires_for_build_wheel(config_settings=None):
    return []


def get_requires_for_build_sdist(config_settings=None):
    return []


def prepare_metadata_for_build_wheel(metadata_directory, config_settings=None):
    return _write_dist_info(metadata_directory, _project())


def _record_line(arcname, data):
    digest = base64.urlsafe_b64encode(hashlib.sha256(data).digest()).rstrip(b"=").decode()
    return f"{arcname},sha256={digest},{len(data)}"


def build_wheel(wheel_directory, config_settings=None, metadata_directory=None):
    project = _project()
    py, abi, plat = _tag()
    build_dir = _build(config_settings)
    with tempfile.TemporaryDirectory(prefix="sand-wheel-") as tmp:
        root = _stage(build_dir, os.path.join(tmp, "stage"))
        dist_info = _write_dist_info(root, project)
        name = f"{project['name']}-{project['version']}-{py}-{abi}-{plat}.whl"
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = sorted(x for x in dirs if x != "__pycache__")
            files += [os.path.join(d, n) for n in sorted(names) if not n.endswith(".pyc")]
        # the dist-info last, RECORD at its end (the wheel format's order)
        files.sort(key=lambda p: (os.path.relpath(p, root).startswith(dist_info), p))
        record = []
        path = os.path.join(wheel_directory, name)
        with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
            for p in files:
                arc = os.path.relpath(p, root).replace(os.sep, "/")
                with open(p, "rb") as f:
                    data = f.read()
                info = zipfile.ZipInfo(arc, date_time=(2020, 1, 1, 0, 0, 0))
                info.external_attr = (os.stat(p).st_mode & 0o777 | 0o100000) << 16
                info.compress_type = zipfile.ZIP_DEFLATED
                z.writestr(info, data)
                record.append(_record_line(arc, data))
            record.append(f"{dist_info}/RECORD,,")
            z.writestr(f"{dist_info}/RECORD", "\n".join(record) + "\n")
    return name


def build_sdist(sdist_directory, config_settings=None):
    """The tracked files (git ls-files) and PKG-INFO in sand-VERSION.tar.gz."""
    project = _project()
    base = f"{project['name']}-{project['version']}"
    try:
        out = subprocess.run(["git", "ls-files", "-z"], cwd=SOURCE, capture_output=True, check=True).stdout
    except (OSError, subprocess.CalledProcessError) as e:
        raise BuildError(f"build_sdist needs a git checkout (git ls-files): {e}") from None
    name = base + ".tar.gz"
    with tarfile.open(os.path.join(sdist_directory, name), "w:gz", format=tarfile.PAX_FORMAT) as t:
        for rel in sorted(p for p in out.decode().split("\0") if p):
            full = os.path.join(SOURCE, rel)
            if os.path.isfile(full):
                t.add(full, arcname=f"{base}/{rel}", recursive=False)
        data = _metadata(project).encode()
        info = tarfile.TarInfo(f"{base}/PKG-INFO")
        info.size = len(data)
        t.addfile(info, io.BytesIO(data))
    return name
