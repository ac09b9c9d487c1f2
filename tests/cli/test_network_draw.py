"""``mumodel network draw``: the picture of a packing and its force chains."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import pytest
from cli_run import run_exit as run
from matplotlib.collections import LineCollection

from mumodel.numeric.figures.network_draw import WIDTH_MAX, draw_network
from mumodel.numeric.network.engine_forces import write_engine_forces
from mumodel.numeric.network.plain import read_plain, write_plain
from mumodel.numeric.network.pour import PourSpec, pour

MAGIC = {"png": b"\x89PNG", "pdf": b"%PDF", "svg": b"<?xml"}


@pytest.fixture(scope="module")
def packing(tmp_path_factory: pytest.TempPathFactory) -> Path:
    folder = tmp_path_factory.mktemp("poured")
    p = pour(PourSpec(grains=30, width=5.0, seed=2))
    write_plain(p.network, folder)
    write_engine_forces(p.network, p.normal, p.tangential, folder / "engine_forces.csv")
    return folder


@pytest.mark.parametrize("fmt", ["png", "pdf", "svg"])
def test_draw_writes_the_picture_in_the_suffixs_format(
    capsys: pytest.CaptureFixture[str], packing: Path, tmp_path: Path, fmt: str
) -> None:
    out = tmp_path / f"chains.{fmt}"
    code, stdout, err = run(capsys, "network", "draw", str(packing), "--out", str(out))
    assert code == 0, err
    assert stdout.strip() == str(out)
    assert out.read_bytes().startswith(MAGIC[fmt])


def test_a_packing_of_1e_minus_300_is_drawn_as_the_same_picture_at_its_own_scale(
    packing: Path,
) -> None:
    """Lengths scaled by 2**-1000 (about 1e-301, exact) and the same forces give the same
    pixels: matplotlib took such axis limits for a singular range and drew a blank picture."""
    import dataclasses
    import io

    net = read_plain(packing).network
    tiny = dataclasses.replace(
        net,
        xy=np.ldexp(net.xy, -1000),
        radius=np.ldexp(net.radius, -1000),
        boundaries=tuple(
            dataclasses.replace(b, point=tuple(np.ldexp(b.point, -1000).tolist()))
            for b in net.boundaries
        ),
    )
    forces = np.linspace(1.0, 2.0, net.contacts)
    pictures = []
    for n in (net, tiny):
        buf = io.BytesIO()
        draw_network(n, forces, "test").savefig(buf, format="png", dpi=100)
        pictures.append(buf.getvalue())
    assert pictures[0] == pictures[1]


def test_an_svg_drawing_is_the_same_bytes_every_time(
    capsys: pytest.CaptureFixture[str], packing: Path, tmp_path: Path
) -> None:
    """Its ids come from the style's fixed salt (svg.hashsalt), which the drawing read only
    while drawn, not while written: two runs differed in their clip-path ids."""
    for k in (1, 2):
        code, _, err = run(
            capsys, "network", "draw", str(packing), "--out", str(tmp_path / f"{k}.svg")
        )
        assert code == 0, err
    assert (tmp_path / "1.svg").read_bytes() == (tmp_path / "2.svg").read_bytes()


def test_the_segments_widths_are_the_engines_normal_forces(packing: Path) -> None:
    net = read_plain(packing).network
    with (packing / "engine_forces.csv").open(encoding="utf-8") as fh:
        rows = {(int(r["i"]), int(r["j"])): float(r["N"]) for r in csv.DictReader(fh)}
    n = np.array([rows[(int(net.ids[i]), int(net.ids[j]) if j >= 0 else int(j))]
                  for i, j in net.pair])  # fmt: skip
    fig = draw_network(net, np.r_[n, np.zeros(net.contacts)], "test")
    (chains,) = [c for c in fig.axes[0].collections if isinstance(c, LineCollection)]
    widths = np.asarray(chains.get_linewidth())
    assert widths.size == int((n > 0).sum())
    assert np.allclose(widths, WIDTH_MAX * n[n > 0] / n.max(), rtol=1e-12)
    # a grain-grain segment runs between the two centres
    k = int(np.flatnonzero((n > 0) & (net.pair[:, 1] >= 0))[0])
    seg = chains.get_segments()[int(np.flatnonzero(n > 0).tolist().index(k))]
    assert np.allclose(seg, net.xy[net.pair[k]])


@pytest.mark.parametrize("which", ["witness-min-floor", "witness-max-floor"])
def test_draw_shows_an_envelope_witness_with_the_moment_balance(
    capsys: pytest.CaptureFixture[str], packing: Path, tmp_path: Path, which: str
) -> None:
    out = tmp_path / "w.png"
    argv = ["network", "draw", str(packing), "--torque", "--forces", which, "--out", str(out)]
    code, _, err = run(capsys, *argv)
    assert code == 0, err
    assert out.read_bytes().startswith(MAGIC["png"])


@pytest.mark.slow
def test_draw_shows_a_draw_of_the_force_network_ensemble(
    capsys: pytest.CaptureFixture[str], packing: Path, tmp_path: Path
) -> None:
    out = tmp_path / "fne.png"
    argv = ["network", "draw", str(packing), "--torque", "--forces", "fne-sample", "--out",
            str(out)]  # fmt: skip
    code, stdout, err = run(capsys, *argv)
    assert code == 0, err
    assert stdout.strip() == str(out)
    assert out.read_bytes().startswith(MAGIC["png"])


@pytest.fixture
def wedged(tmp_path: Path) -> Path:
    """One grain touching the floor and both walls: the walls' friction can wedge it with any
    force, so the floor load has no maximum (a ray of self-stress, with the moment balance too:
    the two walls' frictional torques cancel)."""
    d = tmp_path / "wedged"
    d.mkdir()
    (d / "grains.csv").write_text("id,x,y,r\n0,1,1,1\n", encoding="utf-8")
    (d / "boundaries.csv").write_text(
        "id,x,y,nx,ny,mu,load,name\n-1,0,0,0,1,0.5,,floor\n-2,0,0,1,0,0.5,,left\n"
        "-3,2,0,-1,0,0.5,,right\n",
        encoding="utf-8",
    )
    return d


@pytest.mark.parametrize(
    ("argv", "needle"),
    [
        (["--out", "x.jpg"], "--out must end in .png, .pdf, .svg"),
        (["--forces", "witness-max-floor", "--out", "x.png"], "the floor load has no maximum"),
        (["--torque", "--forces", "witness-max-floor", "--out", "x.png"], "has no maximum"),
    ],
)
def test_draw_refuses_what_it_cannot_draw_in_one_line(
    capsys: pytest.CaptureFixture[str], wedged: Path, tmp_path: Path, argv: list[str],
    needle: str,
) -> None:  # fmt: skip
    out_dir = tmp_path / "pictures"
    out_dir.mkdir()
    argv = [a if not a.startswith("x.") else str(out_dir / a) for a in argv]
    code, out, err = run(capsys, "network", "draw", str(wedged), *argv)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1
    assert needle in err
    assert list(out_dir.iterdir()) == []


def test_draw_without_engine_forces_needs_a_witness(
    capsys: pytest.CaptureFixture[str], packing: Path, tmp_path: Path
) -> None:
    bare = tmp_path / "bare"
    bare.mkdir()
    for name in ("grains.csv", "boundaries.csv", "contacts.csv"):
        (bare / name).write_bytes((packing / name).read_bytes())
    code, _, err = run(capsys, "network", "draw", str(bare), "--forces", "engine",
                       "--out", str(tmp_path / "e.png"))  # fmt: skip
    assert code == 2
    assert "has no engine_forces.csv" in err
    code, _, err = run(capsys, "network", "draw", str(bare), "--out", str(tmp_path / "m.png"))
    assert code == 0, err  # the default without the file: the floor load's minimum


@pytest.mark.parametrize(
    ("cell", "needle"),
    [
        (
            "-1",
            "engine_forces.csv row 2: N must lie in [0, 1e+300] g (got -1: a contact in tension)",
        ),
        ("1e301", "N must lie in [0, 1e+300] g (got 1e+301: beyond the largest force)"),
        ("1_0", "engine_forces.csv row 2: N must be a number (got '1_0')"),
    ],
)
def test_a_bad_engine_force_is_refused_naming_its_row(
    capsys: pytest.CaptureFixture[str], packing: Path, tmp_path: Path, cell: str, needle: str
) -> None:
    bad = tmp_path / "bad"
    bad.mkdir()
    for name in ("grains.csv", "boundaries.csv", "contacts.csv", "engine_forces.csv"):
        (bad / name).write_bytes((packing / name).read_bytes())
    with (bad / "engine_forces.csv").open(encoding="utf-8", newline="") as fh:
        rows = list(csv.reader(fh))
    rows[1][rows[0].index("N")] = cell
    with (bad / "engine_forces.csv").open("w", encoding="utf-8", newline="") as fh:
        csv.writer(fh).writerows(rows)
    code, out, err = run(capsys, "network", "draw", str(bad), "--out", str(tmp_path / "b.png"))
    assert out == ""
    assert code == 2
    assert needle in err
    assert err.count("\n") == 1
    assert not (tmp_path / "b.png").exists()


def test_a_wide_packings_title_and_legend_stay_inside_the_picture(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import matplotlib.image

    # two grains side by side: twice as wide as tall, with a three-line title
    d = tmp_path / "two"
    d.mkdir()
    (d / "grains.csv").write_text("id,x,y,r\n0,0.5,0.5,0.5\n1,1.5,0.5,0.5\n", "utf-8")
    (d / "boundaries.csv").write_text(
        "id,x,y,nx,ny,mu,name\n-1,0,0,0,1,0.5,floor\n-2,0,0,1,0,0.5,left\n-3,2,0,-1,0,0.5,right\n",
        "utf-8",
    )
    (d / "contacts.csv").write_text("i,j,mu\n0,1,0\n0,-1,0.5\n1,-1,0.5\n0,-2,\n1,-3,\n", "utf-8")
    out = tmp_path / "two.png"
    code, _, err = run(capsys, "network", "draw", str(d), "--torque", "--out", str(out))
    assert code == 0, err
    grey = matplotlib.image.imread(out)[..., :3].mean(axis=2)
    edges = [grey[0], grey[-1], grey[:, 0], grey[:, -1]]
    assert all(float(e.min()) > 0.5 for e in edges)  # no ink at any edge: nothing is cut


def test_a_poured_packing_with_rattlers_is_drawn(tmp_path: Path) -> None:
    """The engine's forces cover the rattlers the reader sets aside (seed 2 has some):
    their rows were taken for contacts the packing does not have."""
    from mumodel.numeric.cli import main
    from mumodel.numeric.network.plain import read_plain

    folder = tmp_path / "poured"
    assert main(["pack", "--grains", "60", "--width", "8", "--mu", "0.5", "--seed", "2",
                 "--out", str(folder)]) == 0  # fmt: skip
    assert read_plain(folder).rattlers  # the case at hand
    assert main(["network", "draw", str(folder), "--out", str(tmp_path / "d.png")]) == 0


def test_an_out_that_is_a_link_is_refused_before_the_sampling(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """--forces fne-sample refused a linked --out only after its sampling (174 s)."""
    import mumodel.numeric.network.ensemble as ensemble

    def no_sampling(*args: object, **kwargs: object) -> None:
        raise AssertionError("the sampling ran")

    monkeypatch.setattr(ensemble, "sample_network", no_sampling)
    (tmp_path / "victim").write_text("mine\n", encoding="utf-8")
    link = tmp_path / "chains.png"
    link.symlink_to(tmp_path / "victim")
    code, out, err = run(capsys, "network", "draw", str(tmp_path / "nowhere"), "--forces",
                         "fne-sample", "--out", str(link))  # fmt: skip
    assert (code, out) == (74, "")
    assert err.startswith(f"mumodel: error: --out: {link} is a symbolic link")
    assert (tmp_path / "victim").read_text(encoding="utf-8") == "mine\n"
