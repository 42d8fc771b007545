"""The Debian packages `make package` builds (cmake/package.cmake), built here the same way
(cpack in a temporary directory) and checked from outside: contents, control fields and
dependencies against scripts/install-deps.sh, the unit with systemd-analyze, and, as root
with apt, a real `apt-get install` of the built files, a run of what it installed, and a
purge.

Run by ctest (tests/package/CMakeLists.txt) with /usr/bin/python3.
"""

from __future__ import annotations

import os
import pathlib
import re
import shutil
import signal
import subprocess
from typing import Dict, List

import pytest

from test_systemd import health_check, read_address

REPO = pathlib.Path(os.environ.get("ORIENT_REPO") or pathlib.Path(__file__).resolve().parents[2])
BUILD = pathlib.Path(os.environ.get("ORIENT_BINARY_DIR") or REPO / "build")
VERSION = os.environ.get("ORIENT_VERSION", "0.1.0")
PACKAGES = ["orient", "orient-dev", "python3-orient"]


def run(*args: str, **kwargs) -> subprocess.CompletedProcess:
    return subprocess.run(list(args), capture_output=True, text=True, **kwargs)


def install_deps_list(mode: str) -> List[str]:
    result = run("bash", str(REPO / "scripts" / "install-deps.sh"), mode, "--list", check=True)
    return result.stdout.split()


@pytest.fixture(scope="module")
def debs(tmp_path_factory) -> Dict[str, pathlib.Path]:
    out = tmp_path_factory.mktemp("debs")
    result = run("cpack", "--config", str(BUILD / "CPackConfig.cmake"), "-B", str(out))
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    found = {p.name.split("_")[0]: p for p in out.glob("*.deb")}
    assert sorted(found) == sorted(PACKAGES), sorted(found)
    return found


def contents(deb: pathlib.Path) -> List[str]:
    listing = run("dpkg-deb", "--contents", str(deb), check=True).stdout.splitlines()
    return [line.split()[5].lstrip(".") for line in listing if not line.endswith("/")]


def field(deb: pathlib.Path, name: str) -> str:
    return run("dpkg-deb", "--field", str(deb), name, check=True).stdout.strip()


def depends(deb: pathlib.Path) -> List[str]:
    """The package names of Depends, versions dropped."""
    return [re.sub(r"\s*\(.*\)", "", d).strip() for d in field(deb, "Depends").split(",") if d]


def test_file_names_and_control_fields(debs):
    assert debs["orient"].name == f"orient_{VERSION}-1_amd64.deb"
    assert debs["orient-dev"].name == f"orient-dev_{VERSION}-1_amd64.deb"
    assert debs["python3-orient"].name == f"python3-orient_{VERSION}-1_all.deb"
    for name, deb in debs.items():
        assert field(deb, "Package") == name
        assert field(deb, "Version") == f"{VERSION}-1"
        assert field(deb, "Maintainer")
        assert field(deb, "Description").splitlines()[0] != ""


def test_orient_holds_the_programs_the_unit_its_flags_and_the_docs(debs):
    files = contents(debs["orient"])
    for f in ["/usr/bin/orientd", "/usr/bin/orient", "/usr/lib/systemd/system/orientd.service",
              "/etc/orient/orientd.flags", "/usr/share/doc/orient/README.md",
              "/usr/share/doc/orient/deploy.md", "/usr/share/doc/orient/flags.md"]:
        assert f in files, f
    outside = [f for f in files if not re.match(
        r"/usr/bin/orientd?$|/usr/lib/systemd/system/orientd\.service$|/etc/orient/|"
        r"/usr/share/doc/orient/", f)]
    assert not outside, outside


def test_orient_dev_holds_the_libraries_headers_and_packages(debs):
    files = contents(debs["orient-dev"])
    for f in ["/usr/include/orient/core/orient.h", "/usr/include/orient/client/orient_client.h",
              "/usr/include/orient/v1/convert.pb.h", "/usr/lib/liborient_core.a",
              "/usr/lib/liborient_client.a", "/usr/lib/cmake/Orient/OrientConfig.cmake",
              "/usr/lib/cmake/Orient/OrientConfigVersion.cmake",
              "/usr/lib/pkgconfig/orient-core.pc", "/usr/share/orient/proto/orient/v1/spec.proto"]:
        assert f in files, f
    assert not [f for f in files if "/bin/" in f or f.startswith("/etc")]


def test_python3_orient_holds_the_package_with_its_stubs(debs):
    files = contents(debs["python3-orient"])
    root = "/usr/lib/python3/dist-packages/orient/"
    assert root + "__init__.py" in files
    assert root + "_proto/orient_service_pb2_grpc.py" in files
    assert all(f.startswith(root) for f in files), files


def test_the_shipped_binaries_are_stripped(debs, tmp_path):
    run("dpkg-deb", "-x", str(debs["orient"]), str(tmp_path), check=True)
    for program in ["orientd", "orient"]:
        sections = run("readelf", "-S", str(tmp_path / "usr" / "bin" / program), check=True).stdout
        assert ".debug_info" not in sections, program


def test_orient_depends_on_exactly_the_runtime_packages(debs):
    # dpkg-shlibdeps' list, from the binaries, is install-deps.sh's --runtime list (which
    # tests/deploy holds to what the built binaries load).
    assert sorted(depends(debs["orient"])) == sorted(install_deps_list("--runtime"))
    assert re.search(r"libgrpc\+\+1\.51 \(>= 1\.51", field(debs["orient"], "Depends"))


def test_python3_orient_depends_on_the_python_runtime_packages(debs):
    assert sorted(depends(debs["python3-orient"])) == sorted(install_deps_list("--python-runtime"))
    assert field(debs["python3-orient"], "Architecture") == "all"


def test_orient_dev_depends_on_the_headers_it_includes(debs):
    wanted = depends(debs["orient-dev"])
    assert sorted(wanted) == ["libabsl-dev", "libgrpc++-dev", "libprotobuf-dev"]
    assert set(wanted) <= set(install_deps_list("--build"))


def test_flags_file_is_a_conffile_and_the_maintainer_scripts_parse(debs, tmp_path):
    control = tmp_path / "control"
    run("dpkg-deb", "-e", str(debs["orient"]), str(control), check=True)
    assert (control / "conffiles").read_text().split() == ["/etc/orient/orientd.flags"]
    for script in ["postinst", "prerm", "postrm"]:
        path = control / script
        assert os.access(path, os.X_OK), script
        assert run("sh", "-n", str(path)).returncode == 0, script


def verify_unit(unit: pathlib.Path) -> subprocess.CompletedProcess:
    return run("systemd-analyze", "verify", str(unit))


@pytest.mark.skipif(shutil.which("systemd-analyze") is None,
                    reason="no systemd-analyze (Debian package systemd; scripts/install-deps.sh)")
def test_packaged_unit_verifies_against_the_packaged_orientd(debs, tmp_path):
    root = tmp_path / "root"
    run("dpkg-deb", "-x", str(debs["orient"]), str(root), check=True)
    text = (root / "usr/lib/systemd/system/orientd.service").read_text()
    assert "ExecStart=/usr/bin/orientd --flagfile=/etc/orient/orientd.flags\n" in text
    # Moved to the extracted binary: systemd-analyze checks that ExecStart's program exists.
    unit = tmp_path / "orientd.service"
    unit.write_text(text.replace("/usr/bin/orientd", str(root / "usr/bin/orientd")))
    result = verify_unit(unit)
    assert result.returncode == 0 and not result.stdout + result.stderr, result.stderr
    # And it does fail for a unit whose program is missing.
    unit.write_text(text.replace("/usr/bin/orientd", str(root / "usr/bin/missing")))
    assert verify_unit(unit).returncode != 0
    security = run("systemd-analyze", "security", "--offline=yes", str(unit))
    score = re.search(r"Overall exposure level for orientd\.service: ([0-9.]+)", security.stdout)
    assert score and float(score.group(1)) <= 2.0, security.stdout[-2000:]


def apt_skip_reason() -> str:
    if os.geteuid() != 0:
        return "apt-get install needs root"
    if shutil.which("apt-get") is None:
        return "no apt-get on this machine"
    if os.path.isdir("/run/systemd/system") and not os.environ.get("ORIENT_TEST_APT"):
        return ("systemd runs here, so the package's postinst would start orientd on "
                "127.0.0.1:50051; set ORIENT_TEST_APT=1 to install it anyway")
    installed = [p for p in PACKAGES if run("dpkg-query", "-W", "-f=${Status}", p).stdout
                 .startswith("install ok")]
    if installed:
        return f"{', '.join(installed)} already installed here: not replacing it"
    return ""


@pytest.mark.skipif(bool(apt_skip_reason()), reason=apt_skip_reason() or "-")
def test_apt_get_install_runs_and_purges(debs):
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    try:
        result = run("apt-get", "install", "-y", "--no-install-recommends",
                     *[str(debs[p]) for p in PACKAGES], env=env, timeout=600)
        assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
        for p in PACKAGES:
            status = run("dpkg-query", "-W", "-f=${Status} ${Version}", p).stdout
            assert status == f"install ok installed {VERSION}-1", (p, status)

        # The unit, against the binary apt installed.
        if shutil.which("systemd-analyze"):
            verified = verify_unit(pathlib.Path("/usr/lib/systemd/system/orientd.service"))
            assert verified.returncode == 0 and not verified.stderr, verified.stderr
        # Enabled by the postinst, as Debian enables a package's services.
        assert pathlib.Path(
            "/etc/systemd/system/multi-user.target.wants/orientd.service").is_symlink()

        # What it installed runs: orientd with the installed flags (moved to a free port), the
        # installed CLI and the installed Python package, from their system places.
        process = subprocess.Popen(
            ["/usr/bin/orientd", "--flagfile=/etc/orient/orientd.flags", "--listen=127.0.0.1:0"],
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        try:
            address = read_address(process)
            assert health_check(address) == 1
            cli = run("/usr/bin/orient", "convert", f"--server={address}", "--from=quat@ned",
                      "--to=ypr:deg@ros", input="1,0,0,0\n")
            assert cli.returncode == 0 and cli.stdout == "90,0,0\n", cli.stderr
            clean_env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
            py = run("/usr/bin/python3", "-c",
                     "import sys, orient; assert orient.__file__.startswith('/usr/lib/python3/"
                     "dist-packages/'), orient.__file__\nwith orient.Client(sys.argv[1]) as c: "
                     "print(c.health())", address, env=clean_env)
            assert py.returncode == 0 and py.stdout == "SERVING\n", py.stderr
            # orient-dev's archives, stripped of debug sections, still link a consumer.
            consumer = BUILD / "tests" / "package" / "apt_consumer"
            flags = run("pkg-config", "--cflags", "--libs", "orient-client", "orient-core")
            assert flags.returncode == 0, flags.stderr
            built = run("c++", "-std=c++17", "-o", str(consumer),
                        str(REPO / "tests" / "install" / "consumer" / "consumer.cc"),
                        *flags.stdout.split())
            assert built.returncode == 0, built.stderr[-3000:]
            ran = run(str(consumer), address)
            assert ran.returncode == 0 and ran.stdout.endswith("health SERVING\n"), ran.stderr
            process.send_signal(signal.SIGTERM)
            assert process.wait(timeout=30) == 0
        finally:
            if process.poll() is None:
                process.kill()
                process.wait()
    finally:
        purged = run("apt-get", "purge", "-y", *PACKAGES, env=env, timeout=300)
        assert purged.returncode == 0, purged.stderr[-3000:]
    for gone in ["/usr/bin/orientd", "/etc/orient/orientd.flags",
                 "/usr/lib/systemd/system/orientd.service",
                 "/etc/systemd/system/multi-user.target.wants/orientd.service"]:
        assert not os.path.lexists(gone), f"{gone} left after purge"
