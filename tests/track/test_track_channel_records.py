"""Four-channel records: reading the rails or the channels, refusals in one line, each channel analysed against
its own library levels, and ``railride track analyze`` of a four-channel file (a level file unchanged).

Facts asserted: the channels read from the rails are ``rails_to_channels`` of the columns (exactly, in m from mm
by the factor 1e-3); a level file read through ``read_track`` is bit for bit ``read_profile``'s and its
``track analyze --json`` equals the output recorded before channels existed (tools/recorded-after-issue-19);
a record drawn from FRA 6 in four channels is classified FRA 6 in each channel where the library levels differ
enough for the record's length; the wheelset inputs of a record are its channels interpolated at each
wheelset, the level's bit for bit those of its level record.
"""

import json
import math
from pathlib import Path

import numpy as np
import pytest

from railride.cli import cli
from railride.cli.common import run_main
from railride.errors import InputError, RailrideError
from railride.timedomain.track4 import synthesize_track
from railride.track import (
    CHANNEL_COLUMNS,
    CHANNELS,
    COMPARISON_LEVELS,
    RAIL_COLUMNS,
    MeasuredProfile,
    MeasuredTrack,
    ProfileAnalysis,
    TrackAnalysis,
    analyze_profile,
    channels_of,
    comparison_levels,
    rails_to_channels,
    read_profile,
    read_psd_table,
    read_track,
    read_track_record,
)
from railride.track.spectra import spectrum_names

ROOT = Path(__file__).resolve().parents[2]
EXAMPLES = ROOT / "examples" / "track"


def _write(path, header, columns):
    rows = "\n".join(",".join(f"{v:.10g}" for v in row) for row in zip(*columns))
    path.write_text(",".join(header) + "\n" + rows + "\n")
    return path


@pytest.fixture(scope="module")
def rails():
    """Rails [mm] of a short record with distinct values in each column."""
    rng = np.random.default_rng(11)
    x = np.arange(64) * 0.25
    return x, [rng.normal(0.0, 2.0, x.size).round(4) for _ in range(4)]


@pytest.fixture(scope="module")
def fra6():
    return synthesize_track("fra-6", 20_000.0, 0.25, seed=8)


# ---- reading ---------------------------------------------------------------------------------------------

def test_the_rails_form_gives_rails_to_channels_of_its_columns(tmp_path, rails):
    x, (zl, zr, yl, yr) = rails
    t = read_track_record(_write(tmp_path / "r.csv", ["x_m", "z_left_mm", "z_right_mm", "y_left_mm", "y_right_mm"],
                                 [x, zl, zr, yl, yr]))
    c = rails_to_channels(zl * 1e-3, zr * 1e-3, yl * 1e-3, yr * 1e-3)
    assert list(t.channels) == list(CHANNELS) and t.columns == ("z_left_mm", "z_right_mm", "y_left_mm", "y_right_mm")
    for got, want in zip(t.channels.values(), (c.level, c.alignment, c.cross_level, c.gauge)):
        np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(t.x, x)
    back = t.rails()                           # and back to the rails, within a rounding of the larger rail
    np.testing.assert_allclose(back.z_left, zl * 1e-3, rtol=0, atol=4 * np.spacing(np.abs(c.level).max() + 1e-2))


def test_the_spellings_the_case_and_units_of_each_column(tmp_path, rails):
    x, (zl, zr, yl, yr) = rails
    ref = read_track_record(_write(tmp_path / "a.csv", ["x_m", "z_left_mm", "z_right_mm", "y_left_mm", "y_right_mm"],
                                   [x, zl, zr, yl, yr]))
    other = read_track_record(_write(tmp_path / "b.csv", ["position_m", "Z_L_m", "vertical_right_mm", "lateral_left_mm",
                                                          "y_r_mm"], [x, zl * 1e-3, zr, yl, yr]))
    for a, b in zip(ref.channels.values(), other.channels.values()):
        np.testing.assert_allclose(b, a, rtol=1e-15, atol=1e-18)
    bare = read_track_record(_write(tmp_path / "c.csv", ["x_m", "z_left", "z_right", "y_left", "y_right"],
                                    [x, zl, zr, yl, yr]), units="mm")
    for a, b in zip(ref.channels.values(), bare.channels.values()):
        np.testing.assert_array_equal(b, a)
    for names in list(RAIL_COLUMNS.values()) + list(CHANNEL_COLUMNS.values()):
        assert names[0] in ("z_left", "z_right", "y_left", "y_right", "level", "alignment", "cross_level", "gauge")


def test_the_channels_form_reads_each_channel_in_metres(tmp_path, rails):
    x, cols = rails
    t = read_track(_write(tmp_path / "ch.csv", ["x_m", "level_mm", "alignment_mm", "cross_level_m", "gage_mm",
                                                "curvature_1_per_m"], [x, *cols, np.zeros(x.size)]))
    assert isinstance(t, MeasuredTrack) and t.columns == ("level_mm", "alignment_mm", "cross_level_m", "gage_mm")
    np.testing.assert_array_equal(t.channels["level"], cols[0] * 1e-3)
    np.testing.assert_array_equal(t.channels["cross-level"], cols[2])       # already in m
    np.testing.assert_array_equal(t.channels["gauge"], cols[3] * 1e-3)
    assert list(t.to_pandas().columns) == ["x_m", "level_m", "alignment_m", "cross_level_m", "gauge_m"]


def test_a_level_file_is_read_by_read_profile_exactly(tmp_path):
    path = EXAMPLES / "level.csv"
    a, b = read_track(path), read_profile(path)
    assert isinstance(a, MeasuredProfile) and a.channel == "level" and a.name == b.name
    np.testing.assert_array_equal(a.x, b.x)
    np.testing.assert_array_equal(a.eta, b.eta)
    one = _write(tmp_path / "one.csv", ["x_m", "eta_mm", "alignment_mm"], [np.arange(40.0), np.ones(40), np.ones(40)])
    p = read_track(one, value_column="eta_mm")                 # --column: one column, read as the level
    assert isinstance(p, MeasuredProfile) and p.eta[0] == 1e-3


MISSING = [
    (["x_m", "z_left_mm", "z_right_mm", "y_left_mm"], "rails lacks y_right: it has z_left_mm, z_right_mm, y_left_mm"),
    (["x_m", "z_left_mm", "y_right_mm"], "rails lacks z_right, y_left: it has z_left_mm, y_right_mm"),
    (["x_m", "level_mm", "alignment_mm", "gauge_mm"], "channels lacks cross-level: it has level_mm, alignment_mm, "
                                                       "gauge_mm"),
    (["x_m", "cross_level_mm"], "channels lacks level, alignment, gauge: it has cross_level_mm"),
]


@pytest.mark.parametrize("header, text", MISSING, ids=["one-rail", "two-rails", "one-channel", "three-channels"])
def test_a_missing_channel_is_one_line_naming_it_and_the_columns_found(tmp_path, header, text):
    path = _write(tmp_path / "m.csv", header, [np.arange(40.0)] + [np.zeros(40)] * (len(header) - 1))
    for reader in (read_track, read_track_record):
        with pytest.raises(InputError, match=text) as exc:
            reader(path)
        assert "\n" not in str(exc.value) and str(exc.value).startswith("track record '") and "m.csv': a four" in str(exc.value)


BAD = [
    (["x_m", "z_left_mm", "z_right_mm", "y_left_mm", "y_right_mm", "level_mm"], {}, "rail columns and channel columns"),
    (["x_m", "level_mm", "level_m", "alignment_mm", "cross_level_mm", "gauge_mm"], {}, "2 columns for level"),
    (["x_m", "z_left_mm", "z_l_mm", "z_right_mm", "y_left_mm", "y_right_mm"], {}, "2 columns for z_left"),
    (["x_m", "z_left_mm", "z_right_mm", "y_left_mm", "y_right_mm"], {"units": "m"}, "mixed units"),
    (["x_m", "z_left", "z_right_mm", "y_left_mm", "y_right_mm"], {}, "unit of its column 'z_left' is not stated"),
    (["x_m", "eta_mm"], {}, "no four-channel columns"),
    (["s", "z_left_mm", "z_right_mm", "y_left_mm", "y_right_mm"], {}, "no position column"),
]


@pytest.mark.parametrize("header, kw, text", BAD, ids=["both-forms", "two-units", "two-spellings", "units-disagree",
                                                       "no-unit", "a-level-file", "no-position"])
def test_bad_four_channel_headers_give_one_line(tmp_path, header, kw, text):
    path = _write(tmp_path / "b.csv", header, [np.arange(40.0)] + [np.zeros(40)] * (len(header) - 1))
    with pytest.raises(InputError, match=text) as exc:
        read_track_record(path, **kw)
    assert "\n" not in str(exc.value)


def test_bad_values_are_named_by_their_quantity_and_row(tmp_path):
    x = np.arange(40) * 0.25
    z = np.zeros(40)
    bad = z.copy()
    bad[7] = np.nan
    path = _write(tmp_path / "nan.csv", ["x_m", "z_left_mm", "z_right_mm", "y_left_mm", "y_right_mm"], [x, z, z, bad, z])
    with pytest.raises(InputError, match="y_left at row 8 is nan") as exc:
        read_track(path)
    assert "\n" not in str(exc.value)
    big = z.copy()
    big[3] = 12_000.0                                                    # 12 m in mm
    path = _write(tmp_path / "big.csv", ["x_m", "level_mm", "alignment_mm", "cross_level_mm", "gauge_mm"],
                  [x, z, z, big, z])
    with pytest.raises(InputError, match=r"cross-level at row 4 is 12 m: allowed is \|cross-level\| <= 10 m"):
        read_track(path)
    gap = np.concatenate([x[:20], x[20:] + 1.0])
    path = _write(tmp_path / "gap.csv", ["x_m", "level_mm", "alignment_mm", "cross_level_mm", "gauge_mm"],
                  [gap, z, z, z, z])
    with pytest.raises(InputError, match="uniform sampling"):
        read_track(path)
    text = _write(tmp_path / "t.csv", ["x_m", "level_mm", "alignment_mm", "cross_level_mm", "gauge_mm"],
                  [x, z, z, z, z]).read_text().replace("\n2.5,0,0,0,0\n", "\n2.5,0,0,0 mm,0\n")
    (tmp_path / "t.csv").write_text(text)
    with pytest.raises(InputError, match="cross_level_mm at row 11 is not a number"):
        read_track(tmp_path / "t.csv")


def test_the_record_object_refuses_what_it_cannot_hold():
    x = np.arange(20.0)
    with pytest.raises(RailrideError, match="track channel = 'roll'"):
        MeasuredTrack(x, {"roll": np.zeros(20)})
    with pytest.raises(RailrideError, match="at least one of level"):
        MeasuredTrack(x, {})
    with pytest.raises(InputError, match="20 positions and 19 values"):
        MeasuredTrack(x, {"level": np.zeros(19)})
    t = MeasuredTrack(x, {"level": np.zeros(20)})
    with pytest.raises(RailrideError, match="all four channels for the rails .it lacks alignment, cross-level, gauge"):
        t.rails()
    with pytest.raises(RailrideError, match="a channel of the record 'track': level"):
        t.channel("gauge")
    with pytest.raises(RailrideError, match="profile channel = 'roll'"):
        MeasuredProfile(x, np.zeros(20), "p", "roll")


# ---- the wheelset inputs of a record -----------------------------------------------------------------------

def test_a_records_inputs_are_its_channels_at_each_wheelset_the_level_as_its_level_record_gives(fra6):
    d = np.array([10.78, 8.22, -8.22, -10.78])
    step, n = 0.61, 5000
    blocks = list(fra6.iter_channel_inputs(d, step, n, chunk=1024))
    assert [b["gauge"].shape for b in blocks] == [(1024, 4)] * 4 + [(904, 4)]
    got = {ch: np.concatenate([b[ch] for b in blocks]) for ch in CHANNELS}
    xs = fra6.x[0] + np.arange(n)[:, None] * step + (d - d.min())[None, :]
    for ch in CHANNELS:
        np.testing.assert_array_equal(got[ch], np.interp(xs, fra6.x, fra6.channels[ch]))
    level = np.concatenate(list(fra6.channel("level").iter_wheelset_inputs(d, step, n, chunk=1024)))
    np.testing.assert_array_equal(got["level"], level)
    with pytest.raises(InputError, match="the record 'synthetic fra-6' is 19999.8 m long"):
        next(fra6.iter_channel_inputs(d, 1.0, 20_000))


# ---- the analysis -----------------------------------------------------------------------------------------

def test_comparison_levels_are_the_library_entries_with_the_channel():
    for ch in CHANNELS:
        names = comparison_levels(ch)
        assert names == tuple(n for n in COMPARISON_LEVELS if ch in channels_of(n)) and names
    assert comparison_levels("level") == COMPARISON_LEVELS and comparison_levels("gauge") == ("fra-5", "fra-6")
    with pytest.raises(RailrideError, match="channel = 'roll'"):
        comparison_levels("roll")


def test_each_channel_is_compared_with_its_own_library_levels_and_finds_the_spectrum_it_came_from(fra6):
    a = analyze_profile(fra6, segment_length=500.0)
    assert isinstance(a, TrackAnalysis) and list(a.channels) == list(CHANNELS)
    for ch, x in a.channels.items():
        assert isinstance(x, ProfileAnalysis) and x.channel == ch and x.profile.channel == ch
        assert tuple(x.readings) == comparison_levels(ch)
        assert x.dof == 2 * (fra6.x.size // 2000) and x.segment_length == 500.0
        for b in x.bands:
            assert set(b["levels"]) == set(comparison_levels(ch))
    # D1 of every channel: every other level of the channel is at least 10 % from FRA 6 in sigma (ERRI high, the
    # nearest, 12.7 % in the level and the cross-level), and the ratio of a 20 km estimate (40 segments) scatters
    # by 1.1-1.4 % (one standard deviation over 12 seeds, each channel): within 5 %, the record is FRA 6. The
    # gauge, compared with FRA 5 and 6 only (a factor 2.5 apart), in every band.
    for ch, x in a.channels.items():
        d1 = x.bands[0]
        others = [v for n, v in d1["levels"].items() if n != "fra-6"]
        assert all(abs(math.log(v / d1["levels"]["fra-6"])) > math.log(1.10) for v in others)
        assert d1["nearest"] == "fra-6" and abs(d1["ratio"] - 1) < 0.05, (ch, d1)
    assert [b["nearest"] for b in a.channels["gauge"].bands] == ["fra-6"] * 3
    one = analyze_profile(fra6, segment_length=500.0, channel="gauge")
    assert isinstance(one, ProfileAnalysis) and one.bands == a.channels["gauge"].bands
    np.testing.assert_array_equal(one.psd, a.analysis("gauge").psd)


def test_the_analysis_of_one_channel_equals_that_of_its_single_channel_record(fra6):
    a = analyze_profile(fra6, segment_length=500.0, levels=("erri-high", "fra-6", "fra-1"))
    assert tuple(a.channels["level"].readings) == ("erri-high", "fra-6", "fra-1")
    assert tuple(a.channels["gauge"].readings) == ("fra-6",)
    prof = MeasuredProfile(fra6.x, fra6.channels["alignment"], "x", "alignment")
    b = analyze_profile(prof, segment_length=500.0, levels=("erri-high", "fra-6"))
    np.testing.assert_array_equal(b.psd, a.channels["alignment"].psd)
    assert b.bands == a.channels["alignment"].bands
    with pytest.raises(RailrideError, match="levels = 'fra-1' is invalid: allowed is a library name with the "
                                            "alignment channel"):
        analyze_profile(prof, levels=("fra-6", "fra-1"))
    with pytest.raises(RailrideError, match="at least one library name with the gauge channel"):
        analyze_profile(fra6, levels=("erri-low",))
    with pytest.raises(RailrideError, match="the channel of the record 'x', 'alignment'"):
        analyze_profile(prof, channel="level")
    erri = synthesize_track("erri-low", 2000.0, 0.25, seed=1)
    with pytest.raises(RailrideError, match="a channel of the record 'synthetic erri-low': level, alignment, "
                                            "cross-level"):
        analyze_profile(erri, channel="gauge")


def test_the_tables_dict_and_psd_table_of_a_track_analysis(tmp_path, fra6):
    a = analyze_profile(fra6, segment_length=500.0)
    rows = a.band_rows()
    assert [r["channel"] for r in rows] == [ch for ch in CHANNELS for _ in range(3)]
    titles = [t for t, _ in a.tables()]
    assert titles[0] == "level: level (z_L + z_R)/2 [m]" and all(t.startswith("\n") for t in titles[1:])
    d = a.to_dict()
    assert list(d["channels"]) == list(CHANNELS) and d["dof"] == 80 and d["step_m"] == 0.25
    assert d["channels"]["gauge"]["bands"] == a.channels["gauge"].bands
    assert a.channels["gauge"].to_dict()["channel"] == "gauge" and "channel" not in a.channels["level"].to_dict()
    with pytest.raises(RailrideError, match="a channel for a PSD table, which holds one"):
        a.table_text()
    path = tmp_path / "g.csv"
    path.write_text(a.table_text("cross-level"))
    t = read_psd_table(path, outside="zero")
    assert t.channel == "cross-level"
    np.testing.assert_allclose(t.spatial_psd(a.channels["cross-level"].wavenumber), a.channels["cross-level"].psd,
                               rtol=1e-13)
    assert a.summary_lines()[0].startswith("\nsynthetic fra-6: 19999.8 m at 0.25 m, 4 channels (channels given); "
                                           "Welch 500 m segments")
    assert a.summary_lines()[-1].startswith("  gauge: fra-5 one-sided, fra-6 one-sided")


def test_each_level_has_one_colour_in_every_panel_and_the_leakage_floor_sets_no_limit(fra6):
    """The same library level is drawn in the same colour in each channel's panel, a different one from every
    other level; the y axis spans the estimate and the levels, not the last bins' leakage (their PSD falls to
    ~1e-16 m2/(rad/m) on a record sampled every 0.25 m)."""
    from railride.track.plots import LEVEL_MARGIN, PLAUSIBLE_RANGE

    a = analyze_profile(fra6, segment_length=500.0)
    fig = a.plot()
    colour = {}
    for ax in fig.axes:
        for line in ax.get_lines():
            if line.get_linestyle() == "--":
                colour.setdefault(line.get_label(), set()).add(line.get_color())
    assert all(len(c) == 1 for c in colour.values()) and len(colour) > 2
    assert len({next(iter(c)) for c in colour.values()}) == len(colour)            # one colour per level
    for ax, (channel, an) in zip(fig.axes, a.channels.items()):
        bottom, top = ax.get_ylim()
        phis = [np.asarray(s.spatial_psd(an.wavenumber)) for _, s in an.level_spectra()]
        lowest = min(float(p[p > 0].min()) for p in phis)
        floor = max(np.median(an.psd) / PLAUSIBLE_RANGE, lowest * LEVEL_MARGIN)
        kept = an.lower[an.lower >= floor]
        assert bottom == pytest.approx(min(kept.min(), lowest) / 2, rel=1e-12), channel
        assert bottom > an.psd.min() and top >= an.upper.max()


def test_the_plot_has_a_panel_per_channel_with_its_levels(fra6):
    a = analyze_profile(fra6, segment_length=500.0)
    fig = a.plot()
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_title() for ax in axes] == list(CHANNELS)
    assert [ax.get_ylabel().split(" PSD")[0] for ax in axes] == list(CHANNELS)
    labels = [t.get_text() for t in fig.legends[0].get_texts()]           # one legend, below the panels
    assert labels[:2] == ["95% interval (80 dof)", "the record (Welch)"]
    drawn = {name for ch in CHANNELS for name, _ in a.channels[ch].level_spectra()}
    assert labels[2:2 + len(drawn)] == [n for n in spectrum_names() if n in drawn]
    assert all(ax.get_legend() is None for ax in axes)
    three = synthesize_track("erri-low", 4000.0, 0.25, seed=2)
    b = analyze_profile(three)
    fig = b.plot()
    assert [ax.get_visible() for ax in fig.axes] == [True, True, True, False]
    again = b.plot(fig=fig)                                    # drawn into a given figure, its axes replaced
    assert again is fig and len(fig.axes) == 4 and fig.axes[2].get_title() == "cross-level"
    x = b.channels["cross-level"]
    assert [n for n, _ in x.level_spectra()] == list(comparison_levels("cross-level"))
    assert [s.channel for _, s in x.level_spectra(["fra-5"])] == ["cross-level"]
    assert x.tables() == [("", x.band_rows())]


# ---- the command ------------------------------------------------------------------------------------------

def test_track_analyze_of_a_level_file_is_what_it_was_before_channels(capsys):
    code = run_main(cli, ["track", "analyze", str(EXAMPLES / "level.csv"), "--segment", "200", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    recorded = json.loads((ROOT / "tools" / "recorded-after-issue-19" / "track-analyze.json").read_text())
    assert json.loads(out) == recorded


def test_track_analyze_of_a_four_channel_file(tmp_path, capsys):
    path = str(EXAMPLES / "rails.csv")
    code = run_main(cli, ["track", "analyze", path, "--segment", "200", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    data = json.loads(out)
    assert list(data["channels"]) == list(CHANNELS) and data["columns"][0] == "z_left_mm"
    assert data["units"]["sigma_mm"] == "mm"
    api = analyze_profile(read_track(path), 200.0)
    assert data["channels"]["cross-level"]["bands"] == json.loads(json.dumps(api.channels["cross-level"].bands))
    code = run_main(cli, ["track", "analyze", path, "--segment", "200", "--csv"])
    out, err = capsys.readouterr()
    assert code == 0 and out.splitlines()[0] == "channel,band,wavelength_m,sigma_mm,nearest,ratio,covered"
    assert len(out.splitlines()) == 13
    table = tmp_path / "g.csv"
    code = run_main(cli, ["track", "analyze", path, "--segment", "200", "--channel", "gauge", "--psd-out", str(table),
                          "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    assert json.loads(out)["channel"] == "gauge" and read_psd_table(table, outside="zero").channel == "gauge"
    code = run_main(cli, ["track", "analyze", path, "--psd-out", str(tmp_path / "none.csv")])
    out, err = capsys.readouterr()
    assert code == 2 and err.count("\n") == 1 and not (tmp_path / "none.csv").exists()
    assert err.rstrip().endswith("--channel = missing is invalid: allowed is one of level, alignment, cross-level, "
                                 "gauge with --psd-out (a PSD table holds one channel of the four-channel record)"), err
    code = run_main(cli, ["track", "analyze", str(EXAMPLES / "level.csv"), "--channel", "gauge"])
    out, err = capsys.readouterr()
    assert code == 2 and err.count("\n") == 1 and "'level'" in err
