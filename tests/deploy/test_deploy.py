"""Static checks of docker/ and deploy/k8s/: what can be checked without a Docker engine or a
cluster. Wherever a file names a flag, a port, a path or a package, it is checked against the
real thing: the orientd and orient built here (run, not grepped), scripts/install-deps.sh, the
repository's files and Debian's package database.

Run by ctest (tests/deploy/CMakeLists.txt), or by hand after `make build`:

    PYTHONPATH=build/python /usr/bin/python3 -m pytest tests/deploy
"""

from __future__ import annotations

import math
import os
import pathlib
import re
import select
import shlex
import signal
import subprocess
import time
import urllib.request
from typing import Dict, Iterable, List, Optional, Set, Tuple

import pytest
import yaml  # python3-yaml (scripts/install-deps.sh)

REPO = pathlib.Path(os.environ.get("ORIENT_REPO") or pathlib.Path(__file__).resolve().parents[2])
BINARY_DIR = pathlib.Path(os.environ.get("ORIENT_BINARY_DIR") or REPO / "build")
ORIENTD = os.environ.get("ORIENTD") or str(BINARY_DIR / "bin" / "orientd")
ORIENT_CLI = os.environ.get("ORIENT_CLI") or str(BINARY_DIR / "bin" / "orient")
PYTHON = "/usr/bin/python3"

DOCKERFILE = REPO / "docker" / "Dockerfile"
DOCKERIGNORE = REPO / ".dockerignore"
COMPOSE = REPO / "docker" / "compose.yaml"
K8S = REPO / "deploy" / "k8s"
INSTALL_DEPS = REPO / "scripts" / "install-deps.sh"
GAME_STREAM = REPO / "client" / "python" / "examples" / "game_stream.py"

# orientd's backstop (server/src/main.cc): server->Shutdown(grace_end + 5 s) cancels what is left.
SHUTDOWN_BACKSTOP_S = 5
# Where the Dockerfile's build stage builds: WORKDIR /src, cmake -B build.
DOCKER_BUILD_DIR = "/src/build/"


# --------------------------------------------------------------------------------------------
# Small parsers


def parse_duration_s(text: str) -> float:
    """An Abseil duration flag value (10s, 1m30s, 500ms, 0) in seconds."""
    if text in ("0", "inf"):
        return 0.0 if text == "0" else math.inf
    units = {"h": 3600.0, "m": 60.0, "s": 1.0, "ms": 1e-3, "us": 1e-6, "ns": 1e-9}
    parts = re.findall(r"(\d+(?:\.\d+)?)(ms|us|ns|h|m|s)", text)
    if not parts or "".join(a + b for a, b in parts) != text:
        raise ValueError(f"not an Abseil duration: {text!r}")
    return sum(float(a) * units[b] for a, b in parts)


def parse_cpu(quantity: str) -> float:
    """A Kubernetes CPU quantity ("2", "500m") in CPUs."""
    quantity = str(quantity)
    return float(quantity[:-1]) / 1000 if quantity.endswith("m") else float(quantity)


def parse_memory(quantity: str) -> float:
    """A Kubernetes memory quantity ("128Mi", "1G") in bytes."""
    m = re.fullmatch(r"(\d+(?:\.\d+)?)(Ki|Mi|Gi|Ti|k|M|G|T)?", str(quantity))
    assert m, f"not a memory quantity: {quantity!r}"
    scale = {None: 1, "Ki": 2**10, "Mi": 2**20, "Gi": 2**30, "Ti": 2**40,
             "k": 1e3, "M": 1e6, "G": 1e9, "T": 1e12}[m.group(2)]
    return float(m.group(1)) * scale


def flag_name(arg: str) -> str:
    assert arg.startswith("--"), f"{arg!r} is not a --flag (orientd takes no positional args)"
    return arg[2:].split("=", 1)[0]


def flag_value(args: Iterable[str], name: str) -> Optional[str]:
    value = None
    for arg in args:
        if arg.startswith(f"--{name}="):
            value = arg.split("=", 1)[1]
    return value


class Instruction:
    def __init__(self, keyword: str, rest: str, line: int) -> None:
        self.keyword = keyword
        self.rest = rest
        self.line = line

    def exec_form(self) -> Optional[List[str]]:
        """The JSON (exec) form's list, or None for the shell form."""
        text = self.rest.strip()
        if text.startswith("["):
            return yaml.safe_load(text)  # a JSON array is YAML
        return None

    def __repr__(self) -> str:
        return f"Dockerfile:{self.line}: {self.keyword} {self.rest}"


class Stage:
    def __init__(self, base: str, name: Optional[str]) -> None:
        self.base = base
        self.name = name
        self.instructions: List[Instruction] = []

    def all(self, keyword: str) -> List[Instruction]:
        return [i for i in self.instructions if i.keyword == keyword]

    def last(self, keyword: str) -> Instruction:
        found = self.all(keyword)
        assert found, f"stage {self.name!r} has no {keyword}"
        return found[-1]


def parse_dockerfile(path: pathlib.Path) -> Tuple[Dict[str, str], List[Stage]]:
    """Global ARG defaults and the stages, with continuation lines joined and ARGs resolved
    in FROM."""
    args: Dict[str, str] = {}
    stages: List[Stage] = []
    logical: List[Tuple[int, str]] = []
    pending, start = "", 0
    for number, raw in enumerate(path.read_text().splitlines(), 1):
        stripped = raw.strip()
        if not pending and (not stripped or stripped.startswith("#")):
            continue
        if pending and stripped.startswith("#"):
            continue
        if not pending:
            start = number
        if stripped.endswith("\\"):
            pending += stripped[:-1] + " "
            continue
        logical.append((start, pending + stripped))
        pending = ""
    assert not pending, "the Dockerfile ends inside a continued line"
    for number, text in logical:
        keyword, _, rest = text.partition(" ")
        keyword = keyword.upper()
        if keyword == "ARG" and not stages:
            name, _, default = rest.strip().partition("=")
            args[name] = default
            continue
        if keyword == "FROM":
            words = rest.split()
            words = [w for w in words if not w.startswith("--platform")]
            base = re.sub(r"\$\{(\w+)\}|\$(\w+)", lambda m: args[m.group(1) or m.group(2)],
                          words[0])
            name = words[2] if len(words) >= 3 and words[1].upper() == "AS" else None
            stages.append(Stage(base, name))
            continue
        assert stages, f"Dockerfile:{number}: {keyword} before the first FROM"
        stages[-1].instructions.append(Instruction(keyword, rest, number))
    return args, stages


def copy_parts(instruction: Instruction) -> Tuple[Optional[str], List[str], str]:
    """(--from stage or None, sources, destination) of a COPY."""
    words = instruction.exec_form() or shlex.split(instruction.rest)
    source_stage = None
    plain = []
    for w in words:
        if w.startswith("--from="):
            source_stage = w.split("=", 1)[1]
        elif w.startswith("--"):
            continue
        else:
            plain.append(w)
    assert len(plain) >= 2, f"{instruction}: a COPY needs a source and a destination"
    return source_stage, plain[:-1], plain[-1]


def dockerignore_patterns() -> List[Tuple[bool, str]]:
    patterns = []
    for raw in DOCKERIGNORE.read_text().splitlines():
        line = raw.strip()
        if not line or line.startswith("#"):
            continue
        negate = line.startswith("!")
        patterns.append((negate, line.lstrip("!").strip("/")))
    return patterns


def _pattern_regex(pattern: str) -> "re.Pattern[str]":
    """A .dockerignore pattern (Go's filepath.Match plus `**`) as a regex."""
    out, i = "", 0
    while i < len(pattern):
        if pattern.startswith("**/", i):
            out, i = out + "(?:.*/)?", i + 3
        elif pattern.startswith("**", i):
            out, i = out + ".*", i + 2
        elif pattern[i] == "*":
            out, i = out + "[^/]*", i + 1
        elif pattern[i] == "?":
            out, i = out + "[^/]", i + 1
        else:
            out, i = out + re.escape(pattern[i]), i + 1
    return re.compile(out)


def dockerignored(relpath: str, patterns: List[Tuple[bool, str]]) -> bool:
    """Docker's rule: the last matching pattern wins, and a pattern that matches a directory
    excludes everything under it."""
    parts = relpath.split("/")
    prefixes = ["/".join(parts[: i + 1]) for i in range(len(parts))]
    excluded = False
    for negate, pattern in patterns:
        regex = _pattern_regex(pattern)
        if any(regex.fullmatch(p) for p in prefixes):
            excluded = not negate
    return excluded


def repo_files_under(rel: str) -> List[str]:
    """Files under REPO/rel that a build context would hold: tracked, plus untracked files Git
    does not ignore."""
    try:
        out = subprocess.run(
            ["git", "-C", str(REPO), "ls-files", "--cached", "--others", "--exclude-standard",
             "--", rel],
            check=True, capture_output=True, text=True).stdout.split()
        return [f for f in out if (REPO / f).exists()]
    except (OSError, subprocess.CalledProcessError):
        root = REPO / rel
        if root.is_file():
            return [rel]
        return [str(p.relative_to(REPO)) for p in root.rglob("*") if p.is_file()]


def install_deps_list(*mode: str) -> List[str]:
    out = subprocess.run(["bash", str(INSTALL_DEPS), *mode, "--list"], check=True,
                         capture_output=True, text=True).stdout.split()
    assert out, f"install-deps.sh {' '.join(mode)} --list is empty"
    return out


_DPKG_FILES: Dict[str, str] = {}


def dpkg_owner(path: str) -> Optional[str]:
    """The Debian package owning a file (through symlinks and merged /usr), or None. Reads
    dpkg's file lists once (one `dpkg -S` per file would take half a second each)."""
    if not _DPKG_FILES:
        for listing in pathlib.Path("/var/lib/dpkg/info").glob("*.list"):
            package = listing.name[: -len(".list")].split(":")[0]
            for line in listing.read_text(errors="replace").splitlines():
                _DPKG_FILES.setdefault(line, package)
        assert _DPKG_FILES, "no dpkg file lists in /var/lib/dpkg/info"
    for candidate in (path, os.path.realpath(path)):
        variants = [candidate]
        if candidate.startswith("/usr/"):
            variants.append(candidate[len("/usr"):])  # merged /usr: dpkg knows /lib/...
        else:
            variants.append("/usr" + candidate)
        for v in variants:
            if v in _DPKG_FILES:
                return _DPKG_FILES[v]
    return None


def depends_closure(packages: Iterable[str]) -> Set[str]:
    """The packages and, recursively, every installed package they Depend or Pre-Depend on (as
    recorded by dpkg here: the same bookworm packages the image installs)."""
    seen: Set[str] = set()
    todo = list(packages)
    while todo:
        pkg = todo.pop()
        if pkg in seen:
            continue
        result = subprocess.run(["dpkg-query", "-W", "-f=${Depends}, ${Pre-Depends}", pkg],
                                capture_output=True, text=True)
        if result.returncode != 0:
            continue  # a virtual or absent alternative
        seen.add(pkg)
        for clause in result.stdout.split(","):
            for alternative in clause.split("|"):
                name = alternative.strip().split(" ")[0].split(":")[0]
                if name:
                    todo.append(name)
    return seen


def helpfull_flags(binary: str, *args: str) -> Set[str]:
    result = subprocess.run([binary, *args], capture_output=True, text=True, timeout=30)
    text = result.stdout + result.stderr
    flags = set(re.findall(r"^\s*--([A-Za-z0-9_]+)[ =]", text, re.MULTILINE))
    assert flags, f"{binary} {' '.join(args)} listed no flags:\n{text}"
    return flags


class Orientd:
    """The real orientd with the given args; --listen and --metrics_listen (when given) moved to
    free loopback ports, so that tests never take the real ports."""

    def __init__(self, args: List[str], timeout: float = 20.0) -> None:
        metrics = any(a.startswith("--metrics_listen=") and a != "--metrics_listen=" for a in args)
        args = [a for a in args
                if not a.startswith("--listen=") and not a.startswith("--metrics_listen=")]
        args += ["--listen=127.0.0.1:0"] + (["--metrics_listen=127.0.0.1:0"] if metrics else [])
        self.process = subprocess.Popen([ORIENTD, *args], stdout=subprocess.PIPE,
                                        stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                                        text=True)
        assert self.process.stdout is not None
        deadline = time.monotonic() + timeout
        line = ""
        while time.monotonic() < deadline:
            ready, _, _ = select.select([self.process.stdout], [], [], 0.1)
            if ready:
                line = self.process.stdout.readline()
                break
            if self.process.poll() is not None:
                break
        prefix = "orientd listening on "
        if not line.startswith(prefix):
            self.process.kill()
            _, err = self.process.communicate()
            raise AssertionError(f"orientd {' '.join(args)} did not start: {line!r} {err}")
        self.address = line[len(prefix):].strip()
        self.metrics_address: Optional[str] = None
        if metrics:
            line = self.process.stdout.readline()  # printed right after the first line
            prefix = "orientd metrics on "
            assert line.startswith(prefix), f"orientd printed no metrics address: {line!r}"
            self.metrics_address = line[len(prefix):].strip()

    def scrape(self, path: str = "/metrics") -> str:
        """GET http://METRICS_ADDRESS/PATH (no proxy: it is on loopback)."""
        assert self.metrics_address, "orientd was started without --metrics_listen"
        opener = urllib.request.build_opener(urllib.request.ProxyHandler({}))
        with opener.open(f"http://{self.metrics_address}{path}", timeout=10) as response:
            return response.read().decode()

    def terminate(self, timeout: float = 30.0) -> int:
        """SIGTERM, as docker stop and the kubelet send; returns the exit status."""
        self.process.send_signal(signal.SIGTERM)
        try:
            self.process.communicate(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.communicate()
            raise
        return self.process.returncode


# --------------------------------------------------------------------------------------------
# Fixtures


@pytest.fixture(scope="module")
def dockerfile() -> Tuple[Dict[str, str], List[Stage]]:
    return parse_dockerfile(DOCKERFILE)


@pytest.fixture(scope="module")
def stages(dockerfile) -> Dict[str, Stage]:
    _, all_stages = dockerfile
    named = {s.name: s for s in all_stages if s.name}
    assert len(named) == len(all_stages), "every Dockerfile stage should be named (AS ...)"
    return named


@pytest.fixture(scope="module")
def runtime(dockerfile) -> Stage:
    """The server image: the last stage, what a plain `docker build` produces."""
    _, all_stages = dockerfile
    return all_stages[-1]


@pytest.fixture(scope="module")
def exposed_ports(runtime) -> List[int]:
    ports = [p.split("/")[0] for e in runtime.all("EXPOSE") for p in e.rest.split()]
    assert ports == ["50051", "9464"], (
        f"the runtime stage should EXPOSE 50051 (gRPC) and 9464 (metrics), not {ports}")
    return [int(p) for p in ports]


@pytest.fixture(scope="module")
def exposed_port(exposed_ports) -> int:
    """The gRPC port."""
    return exposed_ports[0]


@pytest.fixture(scope="module")
def metrics_port(exposed_ports) -> int:
    return exposed_ports[1]


@pytest.fixture(scope="module")
def image_user(runtime) -> int:
    user = runtime.last("USER").rest.strip()
    uid = user.split(":")[0]
    assert uid.isdigit(), f"USER {user}: numeric, so Kubernetes' runAsNonRoot can verify it"
    assert int(uid) != 0, "the image must not run as root"
    return int(uid)


@pytest.fixture(scope="module")
def orientd_flags() -> Set[str]:
    return helpfull_flags(ORIENTD, "--helpfull")


@pytest.fixture(scope="module")
def orientd_default_grace_s() -> float:
    result = subprocess.run([ORIENTD, "--helpfull"], capture_output=True, text=True, timeout=30)
    text = result.stdout + result.stderr
    m = re.search(r"--shutdown_grace \(.*?\);\s*default: ([^;]+);", text, re.DOTALL)
    assert m, "orientd --helpfull shows no default for --shutdown_grace"
    return parse_duration_s(m.group(1).strip())


@pytest.fixture(scope="module")
def compose() -> dict:
    data = yaml.safe_load(COMPOSE.read_text())
    assert isinstance(data, dict) and isinstance(data.get("services"), dict)
    return data


@pytest.fixture(scope="module")
def k8s() -> Dict[str, dict]:
    """Every document of deploy/k8s/*.yaml that kustomization.yaml lists, by kind."""
    kustomization = yaml.safe_load((K8S / "kustomization.yaml").read_text())
    by_kind: Dict[str, dict] = {}
    for resource in kustomization["resources"]:
        path = K8S / resource
        assert path.is_file(), f"kustomization.yaml lists {resource}, which does not exist"
        for doc in yaml.safe_load_all(path.read_text()):
            if doc is None:
                continue
            assert doc["kind"] not in by_kind, f"two {doc['kind']} in deploy/k8s"
            by_kind[doc["kind"]] = doc
    return by_kind


@pytest.fixture(scope="module")
def pod(k8s) -> dict:
    return k8s["Deployment"]["spec"]["template"]


@pytest.fixture(scope="module")
def container(pod) -> dict:
    containers = pod["spec"]["containers"]
    assert len(containers) == 1
    return containers[0]


def container_args(container: dict) -> List[str]:
    """The Deployment's args with $(VAR) expanded as the kubelet would, from the container's
    env (resourceFieldRef limits.cpu, divisor 1: the limit rounded up to whole CPUs)."""
    env: Dict[str, str] = {}
    for e in container.get("env", []):
        if "value" in e:
            env[e["name"]] = str(e["value"])
            continue
        ref = e.get("valueFrom", {}).get("resourceFieldRef")
        assert ref, f"env {e['name']}: only value and resourceFieldRef are understood here"
        assert ref["resource"] == "limits.cpu" and str(ref.get("divisor", "1")) == "1"
        env[e["name"]] = str(math.ceil(parse_cpu(container["resources"]["limits"]["cpu"])))
    expanded = []
    for arg in container.get("args", []):
        for var in re.findall(r"\$\((\w+)\)", arg):
            assert var in env, f"arg {arg!r} uses $({var}), which the container's env lacks"
        expanded.append(re.sub(r"\$\((\w+)\)", lambda m: env[m.group(1)], arg))
    return expanded


# --------------------------------------------------------------------------------------------
# scripts/install-deps.sh: one list, with modes


def test_install_deps_modes_are_subsets_of_one_file():
    everything = set(install_deps_list())
    build = install_deps_list("--build")
    python_runtime = install_deps_list("--python-runtime")
    assert set(build) <= everything, "the build packages are part of what `make deps` installs"
    assert set(python_runtime) <= everything
    # The runtime libraries come with the -dev packages `make deps` installs.
    assert set(install_deps_list("--runtime")) <= depends_closure(everything)
    result = subprocess.run(["bash", str(INSTALL_DEPS), "--no-such-mode"], capture_output=True)
    assert result.returncode == 2


SANITIZER_RUNTIME = re.compile(r"lib(asan|ubsan|tsan|lsan)\.so")


def test_runtime_packages_cover_the_binaries_shared_libraries():
    """Every shared library orientd and orient load comes from `install-deps.sh --runtime`
    (directly linked libraries: listed by name; the ones those load: through Debian's
    Depends), so the slim runtime image can start them."""
    runtime = install_deps_list("--runtime")
    closure = depends_closure(runtime)
    for binary in (ORIENTD, ORIENT_CLI):
        needed = re.findall(r"\(NEEDED\)\s+Shared library: \[([^\]]+)\]",
                            subprocess.run(["readelf", "-d", binary], check=True,
                                           capture_output=True, text=True).stdout)
        assert needed, f"readelf found no NEEDED libraries in {binary}"
        resolved = dict(re.findall(r"^\s*(\S+) => (/\S+)",
                                   subprocess.run(["ldd", binary], check=True,
                                                  capture_output=True, text=True).stdout,
                                   re.MULTILINE))
        if any(SANITIZER_RUNTIME.match(lib) for lib in needed):
            # make test-sanitize: its binaries link the sanitizer runtimes (and link without
            # --as-needed), while the image is always built plainly; `make test` checks it.
            pytest.skip(f"{binary} is a sanitizer build, never shipped in the image")
        for lib in needed:
            assert lib in resolved, f"{binary}: ldd cannot find {lib}"
            owner = dpkg_owner(resolved[lib])
            assert owner, f"{resolved[lib]} ({binary}) belongs to no Debian package"
            assert owner in runtime, (
                f"{binary} links {lib} from {owner}, which `install-deps.sh --runtime` lacks")
        for lib, path in resolved.items():
            owner = dpkg_owner(path)
            assert owner in closure, (
                f"{binary} loads {lib} ({path}, package {owner}), which the runtime packages "
                f"do not pull in")


def test_python_runtime_packages_cover_the_game_stream_sample():
    """Every module the Python sample imports (the orient package aside) comes from
    `install-deps.sh --python-runtime` or what it depends on."""
    closure = depends_closure(install_deps_list("--python-runtime"))
    pythonpath = os.environ.get("PYTHONPATH", str(BINARY_DIR / "python"))
    print_modules = (
        "import sys\n"
        "for m in list(sys.modules.values()):\n"
        "    f = getattr(m, '__file__', None)\n"
        "    if f: print(f)\n")
    code = (
        "import importlib.util\n"
        f"spec = importlib.util.spec_from_file_location('game_stream', {str(GAME_STREAM)!r})\n"
        "module = importlib.util.module_from_spec(spec); spec.loader.exec_module(module)\n"
        "import orient\n"
        "c = orient.Client('127.0.0.1:1'); c.close()\n" + print_modules)
    env = {**os.environ, "PYTHONPATH": pythonpath}
    result = subprocess.run([PYTHON, "-c", code], capture_output=True, text=True, timeout=60,
                            env=env)
    assert result.returncode == 0, result.stderr
    # What the interpreter loads on its own through this machine's .pth files (matplotlib's
    # and setuptools' here) is not the sample's.
    bare = subprocess.run([PYTHON, "-c", print_modules], capture_output=True, text=True,
                          timeout=60, env=env)
    assert bare.returncode == 0, bare.stderr
    owners: Set[str] = set()
    for path in sorted(set(result.stdout.split()) - set(bare.stdout.split())):
        real = os.path.realpath(path)
        if real.startswith(os.path.realpath(pythonpath)) or real == str(GAME_STREAM):
            continue  # the orient package and the sample: copied into the image
        owner = dpkg_owner(real)
        assert owner, f"{real} (imported by the sample) belongs to no Debian package"
        owners.add(owner)
    missing = owners - closure
    assert not missing, f"the game-stream image would lack {sorted(missing)}"
    assert {"python3-grpcio", "python3-numpy"} <= owners  # the check saw the real imports


# --------------------------------------------------------------------------------------------
# docker/Dockerfile


def test_dockerfile_stages_are_bookworm(stages, runtime):
    for stage in stages.values():
        assert stage.base in ("debian:bookworm", "debian:bookworm-slim"), stage.base
    assert stages["build"].base == "debian:bookworm"
    assert runtime.base == "debian:bookworm-slim" and runtime.name == "orientd"
    assert stages["game-stream"].base == "debian:bookworm-slim"


def test_dockerfile_installs_only_through_install_deps(stages):
    """Packages come from scripts/install-deps.sh in its modes, never from a list of the
    Dockerfile's own."""
    want = {"build": "--build", "orientd": "--runtime", "game-stream": "--python-runtime"}
    every_package = set(install_deps_list()) | set(install_deps_list("--runtime"))
    for name, stage in stages.items():
        runs = [r.rest for r in stage.all("RUN")]
        for run in runs:
            assert not re.search(r"\b(apt-get|apt|aptitude)\s+(-\S+\s+)*install\b|dpkg -i",
                                 run), f"stage {name} installs packages itself: {run}"
            words = set(re.findall(r"[a-z0-9][a-z0-9.+-]+", run)) - {"cmake", "strip"}
            copied = words & every_package
            assert not copied, f"stage {name} names packages of install-deps.sh: {copied}"
        installs = [r for r in runs if "install-deps.sh" in r]
        assert installs, f"stage {name} does not run scripts/install-deps.sh"
        assert any(re.search(rf"install-deps\.sh\s+{want[name]}\b", r) for r in installs), (
            f"stage {name} should run install-deps.sh {want[name]}")
        # The script it runs is the repository's.
        copies = [copy_parts(c) for c in stage.all("COPY")]
        assert any(src is None and "scripts/install-deps.sh" in srcs for src, srcs, _ in copies)


def test_dockerfile_builds_with_the_projects_cmake(stages):
    runs = " ".join(r.rest for r in stages["build"].all("RUN"))
    assert re.search(r"cmake -S \. -B build\b", runs)
    assert "-DCMAKE_BUILD_TYPE=RelWithDebInfo" in runs
    assert "-DBUILD_TESTING=OFF" in runs
    assert re.search(r"cmake --build build\b", runs)
    assert stages["build"].last("WORKDIR").rest.strip() + "/build/" == DOCKER_BUILD_DIR


def test_dockerfile_copies_exist_and_are_not_dockerignored(stages):
    patterns = dockerignore_patterns()
    for name, stage in stages.items():
        for instruction in stage.all("COPY"):
            source_stage, sources, _ = copy_parts(instruction)
            for source in sources:
                if source_stage is not None:
                    assert source_stage in stages, f"{instruction}: no stage {source_stage}"
                    continue
                path = REPO / source
                assert path.exists(), f"{instruction}: {source} does not exist"
                files = repo_files_under(source)
                assert files, f"{instruction}: {source} holds no file"
                ignored = [f for f in files if dockerignored(f, patterns)]
                assert not ignored, f"{instruction}: .dockerignore excludes {ignored[:5]}"


def test_dockerignore_keeps_the_context_small():
    patterns = dockerignore_patterns()
    for heavy in (".git/HEAD", "build/bin/orientd", "build-sanitize/CMakeCache.txt",
                  "client/python/orient/__pycache__/x.pyc"):
        assert dockerignored(heavy, patterns), f".dockerignore lets {heavy} into the context"
    assert not dockerignored("client/python/orient/client.py", patterns)


def test_dockerfile_copies_from_the_build_what_the_build_makes(stages):
    """COPY --from=build of /src/build/X: X is what the same CMake build makes here."""
    for name, stage in stages.items():
        for instruction in stage.all("COPY"):
            source_stage, sources, _ = copy_parts(instruction)
            if source_stage != "build":
                continue
            for source in sources:
                assert source.startswith(DOCKER_BUILD_DIR), instruction
                local = BINARY_DIR / source[len(DOCKER_BUILD_DIR):]
                assert local.exists(), f"{instruction}: the build makes no {local}"


def test_dockerfile_build_stage_has_every_source_the_build_reads(stages):
    """The top CMakeLists.txt's subdirectories and the sources' #include "DIR/..." are all
    copied, or skipped by the build (tests under BUILD_TESTING, bench only if it exists)."""
    copied = set()
    for instruction in stages["build"].all("COPY"):
        source_stage, sources, _ = copy_parts(instruction)
        if source_stage is None:
            copied.update(s.strip("/").split("/")[0] for s in sources)
    lines = (REPO / "CMakeLists.txt").read_text().splitlines()
    for i, line in enumerate(lines):
        m = re.match(r"\s*add_subdirectory\((\w+)\)", line)
        if not m or m.group(1) in copied:
            continue
        guard = lines[i - 1].strip() if i else ""
        assert (f"/{m.group(1)}/CMakeLists.txt" in guard and "EXISTS" in guard) or \
            guard == "if(BUILD_TESTING)", (
            f"CMakeLists.txt adds {m.group(1)}/ unconditionally; the Dockerfile does not copy it")
    top_dirs = {p.name for p in REPO.iterdir() if p.is_dir()}
    for directory in sorted(copied & top_dirs):
        for f in repo_files_under(directory):
            if not f.endswith((".cc", ".h")):
                continue
            for inc in re.findall(r'#include "([^/"]+)/', (REPO / f).read_text(errors="replace")):
                assert inc not in top_dirs or inc in copied, (
                    f"{f} includes {inc}/..., which the Dockerfile's build stage does not copy")


def test_dockerfile_build_stage_configures_from_what_it_copies(stages, tmp_path):
    """The build stage's own cmake configure command, run here in a directory holding only
    what that stage copies (as filtered by .dockerignore): it configures."""
    patterns = dockerignore_patterns()
    workdir = stages["build"].last("WORKDIR").rest.strip()
    context = tmp_path / "src"
    context.mkdir()
    for instruction in stages["build"].all("COPY"):
        source_stage, sources, destination = copy_parts(instruction)
        assert source_stage is None, instruction
        assert destination.startswith(workdir) or not destination.startswith("/"), instruction
        for source in sources:
            for f in repo_files_under(source):
                if dockerignored(f, patterns):
                    continue
                target = context / destination / os.path.relpath(f, source) \
                    if (REPO / source).is_dir() else context / destination
                target.parent.mkdir(parents=True, exist_ok=True)
                target.write_bytes((REPO / f).read_bytes())
    runs = " ".join(r.rest for r in stages["build"].all("RUN"))
    configure = re.search(r"cmake -S \. -B build[^&;]*", runs)
    assert configure, "the build stage runs no `cmake -S . -B build`"
    result = subprocess.run(shlex.split(configure.group(0)), cwd=context, capture_output=True,
                            text=True, timeout=240)
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert (context / "build" / "CMakeCache.txt").is_file()


def test_runtime_image_runs_orientd_on_the_exposed_port(runtime, exposed_port, image_user,
                                                        orientd_flags, metrics_port):
    copied = set()
    for instruction in runtime.all("COPY"):
        source_stage, sources, destination = copy_parts(instruction)
        assert source_stage == "build" or sources == ["scripts/install-deps.sh"], instruction
        if source_stage == "build":
            assert destination.rstrip("/") == "/usr/local/bin", instruction
            copied.update(os.path.basename(s) for s in sources)
    assert copied == {"orientd", "orient"}, f"the runtime image ships {copied}"
    entrypoint = runtime.last("ENTRYPOINT").exec_form()
    cmd = runtime.last("CMD").exec_form()
    assert entrypoint == ["orientd"] and cmd is not None
    for arg in cmd:
        assert flag_name(arg) in orientd_flags, f"CMD passes {arg}, unknown to orientd"
    assert flag_value(cmd, "listen") == f"0.0.0.0:{exposed_port}"
    assert flag_value(cmd, "metrics_listen") == f"0.0.0.0:{metrics_port}"
    # The image's own command serves metrics.
    server = Orientd(cmd)
    try:
        assert "# TYPE orient_samples_total counter" in server.scrape()
    finally:
        assert server.terminate() == 0
    # The run-time user is the one created in the image (and not root: image_user).
    assert any(f"--uid {image_user}" in r.rest for r in runtime.all("RUN"))


def test_healthcheck_is_orient_health_and_answers(runtime, exposed_port):
    """HEALTHCHECK runs `orient health` on the exposed port; run here against a real orientd,
    it exits 0 (SERVING), and non-zero once nothing serves."""
    healthcheck = runtime.last("HEALTHCHECK").rest
    m = re.search(r"\bCMD\s+(\[.*\])\s*$", healthcheck)
    assert m, f"HEALTHCHECK should use the exec form: {healthcheck}"
    command = yaml.safe_load(m.group(1))
    assert command[:2] == ["orient", "health"], command
    health_flags = helpfull_flags(ORIENT_CLI, "health", "--help")
    for arg in command[2:]:
        assert flag_name(arg) in health_flags, f"`orient health` has no flag {arg}"
    assert flag_value(command, "server") == f"127.0.0.1:{exposed_port}"
    timeout = flag_value(command, "timeout")
    interval = re.search(r"--timeout=(\S+)", healthcheck.split("CMD")[0])
    if timeout and interval:
        assert parse_duration_s(timeout) < parse_duration_s(interval.group(1))

    server = Orientd(runtime.last("CMD").exec_form())
    try:
        args = [ORIENT_CLI, *command[1:]]
        args = [a if not a.startswith("--server=") else f"--server={server.address}"
                for a in args]
        result = subprocess.run(args, capture_output=True, text=True, timeout=30)
        assert result.returncode == 0 and result.stdout.strip() == "SERVING", result
    finally:
        assert server.terminate() == 0
    result = subprocess.run(args, capture_output=True, text=True, timeout=30)
    assert result.returncode != 0, "orient health should fail when nothing serves"


def test_game_stream_stage_runs_the_sample(stages):
    stage = stages["game-stream"]
    destinations = {}
    for instruction in stage.all("COPY"):
        source_stage, sources, destination = copy_parts(instruction)
        for s in sources:
            destinations[(source_stage, s)] = destination
    sample = destinations[(None, "client/python/examples/game_stream.py")]
    package = destinations[("build", DOCKER_BUILD_DIR + "python")]
    env = " ".join(e.rest for e in stage.all("ENV"))
    assert f"PYTHONPATH={package}" in env
    entrypoint = stage.last("ENTRYPOINT").exec_form()
    assert entrypoint == [PYTHON, sample]
    check_game_stream_args(stage.last("CMD").exec_form())
    uid = stage.last("USER").rest.split(":")[0]
    assert uid.isdigit() and int(uid) != 0


def check_game_stream_args(args: List[str]) -> None:
    """The args are flags game_stream.py's own --help lists."""
    pythonpath = os.environ.get("PYTHONPATH", str(BINARY_DIR / "python"))
    result = subprocess.run([PYTHON, str(GAME_STREAM), "--help"], capture_output=True,
                            text=True, timeout=60, env={**os.environ, "PYTHONPATH": pythonpath})
    assert result.returncode == 0, result.stderr
    known = set(re.findall(r"^\s+--([a-z_]+)", result.stdout, re.MULTILINE))
    assert {"server", "output"} <= known, result.stdout
    for arg in args:
        assert flag_name(arg) in known, f"game_stream.py has no flag {arg}"


# --------------------------------------------------------------------------------------------
# docker/compose.yaml


def test_compose_builds_the_dockerfiles_stages(compose, stages, k8s):
    for name, service in compose["services"].items():
        build = service["build"]
        context = (COMPOSE.parent / build["context"]).resolve()
        assert context == REPO.resolve(), f"{name}: the build context should be the repo root"
        assert (context / build["dockerfile"]).resolve() == DOCKERFILE.resolve()
        assert build["target"] in stages, f"{name}: no stage {build['target']}"
    assert compose["services"]["orientd"]["build"]["target"] == "orientd"
    assert compose["services"]["game-stream"]["build"]["target"] == "game-stream"
    # One image name for the server, in compose and in the cluster.
    image = compose["services"]["orientd"]["image"]
    deployed = k8s["Deployment"]["spec"]["template"]["spec"]["containers"][0]["image"]
    assert image.split(":")[0] == deployed.split(":")[0], (image, deployed)
    assert f"-t {image}" in DOCKERFILE.read_text(), "the Dockerfile's usage names another tag"


def test_compose_orientd_ports_and_flags(compose, exposed_port, metrics_port, orientd_flags,
                                         orientd_default_grace_s):
    service = compose["services"]["orientd"]
    command = service["command"]
    for arg in command:
        assert flag_name(arg) in orientd_flags, f"compose passes {arg}, unknown to orientd"
    assert flag_value(command, "listen") == f"0.0.0.0:{exposed_port}"
    assert flag_value(command, "metrics_listen") == f"0.0.0.0:{metrics_port}"
    published = [str(p).rsplit(":", 1)[-1].split("/")[0] for p in service["ports"]]
    assert published == [str(exposed_port), str(metrics_port)], service["ports"]
    for port in service["ports"]:
        assert str(port).startswith("127.0.0.1:"), f"{port}: publish on the host's loopback only"
    grace = flag_value(command, "shutdown_grace")
    grace_s = parse_duration_s(grace) if grace else orientd_default_grace_s
    assert parse_duration_s(service["stop_grace_period"]) >= grace_s + SHUTDOWN_BACKSTOP_S
    server = Orientd(command)
    assert server.terminate() == 0


def test_compose_client_waits_for_health(compose, runtime, exposed_port):
    service = compose["services"]["game-stream"]
    assert service["depends_on"]["orientd"]["condition"] == "service_healthy"
    # service_healthy needs a health check: the image's (or one in compose).
    assert runtime.all("HEALTHCHECK") or "healthcheck" in compose["services"]["orientd"]
    command = service["command"]
    check_game_stream_args(command)
    assert flag_value(command, "server") == f"orientd:{exposed_port}"


# --------------------------------------------------------------------------------------------
# deploy/k8s


def test_k8s_every_manifest_is_applied_or_an_example(k8s):
    listed = set(yaml.safe_load((K8S / "kustomization.yaml").read_text())["resources"])
    for path in K8S.glob("*.yaml"):
        list(yaml.safe_load_all(path.read_text()))  # parses
        if path.name != "kustomization.yaml" and path.name not in listed:
            assert path.name.endswith(".example.yaml"), f"{path.name} is not in kustomization"
    assert {"Deployment", "Service", "HorizontalPodAutoscaler", "NetworkPolicy",
            "PodDisruptionBudget"} <= set(k8s)


def test_k8s_args_are_orientd_flags_and_start_it(pod, container, orientd_flags, exposed_port,
                                                 metrics_port):
    args = container_args(container)
    for arg in args:
        assert flag_name(arg) in orientd_flags, f"the Deployment passes {arg}, unknown to orientd"
    assert flag_value(args, "listen") == f"0.0.0.0:{exposed_port}"
    assert flag_value(args, "metrics_listen") == f"0.0.0.0:{metrics_port}"
    ports = {p["name"]: p["containerPort"] for p in container["ports"]}
    assert ports == {"grpc": exposed_port, "metrics": metrics_port}
    # The scrape annotations name the metrics port and the path orientd serves.
    annotations = pod["metadata"]["annotations"]
    assert annotations["prometheus.io/scrape"] == "true"
    assert annotations["prometheus.io/port"] == str(metrics_port)
    path = annotations["prometheus.io/path"]
    server = Orientd(args)  # the pod's own flags: it starts, serves metrics, SIGTERM exits 0
    try:
        assert "# TYPE orient_active_streams gauge" in server.scrape(path)
    finally:
        assert server.terminate() == 0


def test_k8s_flag_check_can_fail(orientd_flags):
    assert "no_such_flag_for_the_test" not in orientd_flags
    with pytest.raises(AssertionError):
        Orientd(["--no_such_flag_for_the_test=1"])


def test_k8s_probes_are_native_grpc_on_the_serving_port(container):
    port_names = {p["name"]: p["containerPort"] for p in container["ports"] if "name" in p}
    server = Orientd(container_args(container))
    try:
        for kind in ("readinessProbe", "livenessProbe", "startupProbe"):
            probe = container[kind]
            assert set(probe) & {"grpc", "httpGet", "tcpSocket", "exec"} == {"grpc"}, kind
            port = probe["grpc"]["port"]
            assert port in port_names.values(), f"{kind} probes port {port}"
            # What the kubelet asks, asked of the real orientd: SERVING.
            service = probe["grpc"].get("service", "")
            result = subprocess.run([ORIENT_CLI, "health", f"--server={server.address}",
                                     f"--service={service}"], capture_output=True, text=True,
                                    timeout=30)
            assert result.returncode == 0 and result.stdout.strip() == "SERVING", (kind, result)
    finally:
        assert server.terminate() == 0


def test_k8s_grace_period_covers_the_servers_shutdown(pod, container, orientd_default_grace_s):
    grace = flag_value(container_args(container), "shutdown_grace")
    grace_s = parse_duration_s(grace) if grace else orientd_default_grace_s
    assert grace_s >= orientd_default_grace_s or grace is not None
    pre_stop = container.get("lifecycle", {}).get("preStop", {})
    sleep_s = 0.0
    if pre_stop:
        command = pre_stop["exec"]["command"]
        assert os.path.basename(command[0]) == "sleep" and len(command) == 2
        assert command[0] == "/bin/sleep"  # in debian:bookworm-slim (coreutils)
        sleep_s = float(command[1])
    period = pod["spec"]["terminationGracePeriodSeconds"]
    assert period >= orientd_default_grace_s
    assert period >= sleep_s + grace_s + SHUTDOWN_BACKSTOP_S, (
        f"terminationGracePeriodSeconds {period} < preStop {sleep_s} + --shutdown_grace "
        f"{grace_s} + orientd's backstop {SHUTDOWN_BACKSTOP_S}")
    # A liveness failure must not kill a pod that is only draining.
    live = container["livenessProbe"]
    assert live.get("periodSeconds", 10) * live.get("failureThreshold", 3) > grace_s


def test_k8s_runs_as_the_images_non_root_user(pod, container, image_user):
    pod_security = pod["spec"]["securityContext"]
    assert pod_security["runAsNonRoot"] is True
    assert pod_security["runAsUser"] == image_user
    security = container["securityContext"]
    assert security["allowPrivilegeEscalation"] is False
    assert security["readOnlyRootFilesystem"] is True
    assert security["capabilities"]["drop"] == ["ALL"]


def test_k8s_resources(container):
    resources = container["resources"]
    for key in ("cpu", "memory"):
        assert key in resources["requests"] and key in resources["limits"], key
    assert parse_cpu(resources["requests"]["cpu"]) <= parse_cpu(resources["limits"]["cpu"])
    assert parse_memory(resources["requests"]["memory"]) <= \
        parse_memory(resources["limits"]["memory"])


def test_k8s_headless_service_selects_the_pods(k8s, pod, container):
    labels = pod["metadata"]["labels"]
    service = k8s["Service"]
    assert service["spec"]["clusterIP"] == "None", "the Service must be headless"
    assert service["spec"]["selector"].items() <= labels.items()
    assert k8s["Deployment"]["spec"]["selector"]["matchLabels"].items() <= labels.items()
    port_names = {p["name"]: p["containerPort"] for p in container["ports"]}
    for port in service["spec"]["ports"]:
        target = port.get("targetPort", port["port"])
        assert port_names.get(target, target) in port_names.values()


def test_k8s_hpa_scales_the_deployment_on_cpu(k8s, container):
    hpa = k8s["HorizontalPodAutoscaler"]
    assert hpa["apiVersion"] == "autoscaling/v2"
    target = hpa["spec"]["scaleTargetRef"]
    assert target["kind"] == "Deployment"
    assert target["name"] == k8s["Deployment"]["metadata"]["name"]
    cpu = [m for m in hpa["spec"]["metrics"]
           if m["type"] == "Resource" and m["resource"]["name"] == "cpu"]
    assert cpu and cpu[0]["resource"]["target"]["type"] == "Utilization"
    assert "cpu" in container["resources"]["requests"], "Utilization is of the CPU request"
    assert 1 <= hpa["spec"]["minReplicas"] <= hpa["spec"]["maxReplicas"]
    assert "replicas" not in k8s["Deployment"]["spec"], "the HPA owns the replica count"


def test_k8s_network_policy_and_pdb_select_the_pods(k8s, pod, exposed_port, metrics_port):
    labels = pod["metadata"]["labels"]
    policy = k8s["NetworkPolicy"]["spec"]
    assert policy["podSelector"]["matchLabels"].items() <= labels.items()
    ports = [p["port"] for rule in policy["ingress"] for p in rule["ports"]]
    assert ports == [exposed_port, metrics_port]
    # The clients reach gRPC only; the metrics port is for the scraper only.
    grpc_rule, metrics_rule = policy["ingress"]
    assert grpc_rule["from"] == [{"podSelector": {"matchLabels": {"orient-client": "true"}}}]
    assert all("namespaceSelector" in peer for peer in metrics_rule["from"])
    pdb = k8s["PodDisruptionBudget"]["spec"]
    assert pdb["selector"]["matchLabels"].items() <= labels.items()


# The Secret keys each Secret type or example holds (kubernetes.io/tls: tls.crt and tls.key).
def secret_keys(secret: dict) -> Set[str]:
    keys = set(secret.get("data") or {}) | set(secret.get("stringData") or {})
    if secret.get("type") == "kubernetes.io/tls":
        keys |= {"tls.crt", "tls.key"}
    return keys


# The security flags of orientd that read a mounted Secret file.
SECRET_FILE_FLAGS = {"tls_cert", "tls_key", "tls_client_ca", "auth_token_file"}


def test_k8s_secrets_are_mounted_as_files_and_optional_unless_used(pod, container, orientd_flags):
    volumes = {v["name"]: v for v in pod["spec"]["volumes"]}
    mounts = {m["name"]: m for m in container["volumeMounts"]}
    assert set(mounts) <= set(volumes)
    secrets = {name: v["secret"] for name, v in volumes.items() if "secret" in v}
    assert {"tls", "auth"} <= set(secrets)
    assert SECRET_FILE_FLAGS <= orientd_flags, "orientd lost a security flag"
    example = {s["metadata"]["name"]: s
               for s in yaml.safe_load_all((K8S / "secrets.example.yaml").read_text())}
    assert set(example) == {s["secretName"] for s in secrets.values()}
    args = container_args(container)
    # The security args, live or commented out ("# - --flag=PATH"), each read a file of a
    # mounted Secret that its example holds.
    commented = re.findall(r"^\s*#\s*-\s*(--[a-z_]+=\S+)\s*$",
                           (K8S / "deployment.yaml").read_text(), re.MULTILINE)
    security_args = [a for a in args + commented if flag_name(a) in SECRET_FILE_FLAGS]
    assert {flag_name(a) for a in commented} >= {"tls_cert", "tls_key", "auth_token_file"} or \
        {flag_name(a) for a in args} >= {"tls_cert", "tls_key", "auth_token_file"}
    for arg in security_args:
        path = pathlib.PurePosixPath(arg.split("=", 1)[1])
        owners = [name for name, m in mounts.items()
                  if path.parent == pathlib.PurePosixPath(m["mountPath"])]
        assert owners, f"{arg}: no volume is mounted at {path.parent}"
        secret = secrets[owners[0]]
        assert path.name in secret_keys(example[secret["secretName"]]), \
            f"{arg}: Secret {secret['secretName']} has no key {path.name}"
    for name, secret in secrets.items():
        assert mounts[name]["readOnly"] is True
        used = any(arg.split("=", 1)[1].startswith(mounts[name]["mountPath"] + "/")
                   for arg in args if flag_name(arg) in SECRET_FILE_FLAGS)
        # Unused: a missing Secret must not keep the pod from starting. Used: it must, so the
        # pod waits in ContainerCreating instead of orientd exiting 2 at start.
        assert secret.get("optional") is (not used), (
            f"Secret volume {name}: optional should be {not used} ("
            f"{'read' if used else 'not read'} by the args)")
