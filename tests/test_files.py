"""The shipped worlds, robots and controllers are found in a checkout and in an installed wheel."""

import importlib.util
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import huntgather as hg
from huntgather.config import ConfigError
from huntgather.files import KINDS, shipped, shipped_dir

ROOT = Path(__file__).resolve().parents[1]


def test_a_checkout_finds_its_own_yaml_files():
    assert shipped_dir("worlds") == ROOT / "worlds"
    assert shipped("robots", "corgi") == ROOT / "robots" / "corgi.yaml"
    assert shipped("controllers", "paper-fig2.yaml") == ROOT / "controllers" / "paper-fig2.yaml"


def test_an_unknown_name_or_kind_is_one_clear_error():
    with pytest.raises(FileNotFoundError, match="did you mean 'paper-arena'"):
        shipped("worlds", "paper-arana")
    with pytest.raises(ValueError, match="unknown kind 'maps'"):
        shipped_dir("maps")


def test_an_installed_wheel_carries_the_files_and_finds_them(tmp_path):
    wheels, prefix, source = tmp_path / "dist", tmp_path / "prefix", tmp_path / "source"
    for part in ("src", *KINDS):
        shutil.copytree(ROOT / part, source / part, ignore=shutil.ignore_patterns("__pycache__"))
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(ROOT / name, source / name)
    build = [sys.executable, "-m", "pip", "--disable-pip-version-check", "-q", "wheel", str(source)]
    build += ["--no-deps", "--no-build-isolation", "-w", str(wheels)]
    subprocess.run(build, check=True, cwd=tmp_path, capture_output=True)
    (wheel,) = wheels.glob("huntgather-*.whl")
    # Unpacked as an installer lays a wheel out under a prefix (pip itself would first
    # uninstall the huntgather this test runs from).
    site = prefix / "lib" / "python3.11" / "site-packages"
    with zipfile.ZipFile(wheel) as archive:
        for name in archive.namelist():
            data = name.split(".data/data/", 1)
            target = prefix / data[1] if len(data) == 2 else site / name
            target.parent.mkdir(parents=True, exist_ok=True)
            target.write_bytes(archive.read(name))
    spec = importlib.util.spec_from_file_location("installed_files", site / "huntgather/files.py")
    files = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(files)
    for kind in files.KINDS:
        here = files.shipped_dir(kind)
        assert here == prefix / "share" / "huntgather" / kind
        assert sorted(p.name for p in here.glob("*.yaml")) == sorted(
            p.name for p in (ROOT / kind).glob("*.yaml")
        )


def test_worlds_and_robots_load_by_their_shipped_names_from_anywhere(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert hg.load_world("paper-arena").config.name == "paper-arena"
    assert hg.load_robot("corgi").config == hg.load_robot(ROOT / "robots" / "corgi.yaml").config
    (tmp_path / "paper-arena").write_text("name: mine\narena: {width: 2.0, height: 2.0}\n")
    assert hg.load_world("paper-arena").config.name == "mine"  # a file here wins


def test_a_misspelt_shipped_name_is_one_line_with_a_suggestion(tmp_path, monkeypatch, cli):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError, match="did you mean the shipped world 'paper-arena'"):
        hg.load_world("paper-arana")
    with pytest.raises(ConfigError, match=r"no such file$"):
        hg.load_world("kitchen")
    code, _, err = cli(["run", "--world", "paper-arana", "--seconds", "1"])
    assert code == 2
    assert err.strip() == (
        "error: paper-arana: no such file (did you mean the shipped world 'paper-arena'?)"
    )
