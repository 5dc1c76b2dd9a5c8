"""PSD tables that state their channel: the header key, a table read as another channel, angle units refused.

Facts asserted: a table's ``# channel = ...`` line is its ``channel`` and does not change its numbers (a table
stating a channel gives the same Φ as without the line); a table of an angle PSD is refused in one line that
names the field, the column found, its unit and the length columns allowed; the vertical run's ``[track]
psd_file`` and ``railride track show --channel`` refuse a table stating another channel.
"""

import numpy as np
import pytest

from railride.cli import cli
from railride.cli.common import run_main
from railride.config import load_config
from railride.errors import ConfigError, InputError, RailrideError
from railride.track import CHANNELS, ORE_LOW, psd_table_text, read_psd_table, spectrum_from_dict, track_spectrum
from railride.track.tables import ANGLE_PSD_COLUMNS, HEADER_KEYS, PSD_UNITS, TabulatedSpectrum

W = np.geomspace(1e-3, 1e2, 40)


def _table(tmp_path, name, channel_line=None, column="psd_m2_per_rad_per_m", values=None):
    lines = ["# convention = railride"] + ([f"# channel = {channel_line}"] if channel_line else [])
    values = ORE_LOW.spatial_psd(W) if values is None else values
    lines += [f"wavenumber_rad_per_m,{column}"] + [f"{float(w)!r},{float(p)!r}" for w, p in zip(W, values)]
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


def test_the_channel_line_is_the_tables_channel_and_leaves_its_numbers(tmp_path):
    plain = read_psd_table(_table(tmp_path, "plain.csv"))
    assert plain.channel is None and set(HEADER_KEYS) == {"convention", "channel"}
    for line, channel in (("alignment", "alignment"), ("cross_level", "cross-level"), ("Cross-Level", "cross-level"),
                          ("gauge", "gauge")):
        t = read_psd_table(_table(tmp_path, "c.csv", line))
        assert t.channel == channel and t.conversion.endswith(f"; channel {channel}")
        np.testing.assert_array_equal(t.psd, plain.psd)
        assert track_spectrum(t, channel=channel) is t
        with pytest.raises(RailrideError, match=f"the channel of the spectrum given .'{channel}'"):
            track_spectrum(t, channel="level")
    t = read_psd_table(_table(tmp_path, "asked.csv"), channel="gauge")        # a silent file takes the caller's
    assert t.channel == "gauge"
    assert spectrum_from_dict(t.to_dict()).channel == "gauge" and "channel" not in plain.to_dict()


def test_a_table_stating_another_channel_or_none_known_is_one_line(tmp_path):
    path = _table(tmp_path, "xl.csv", "cross-level")
    with pytest.raises(InputError, match="'# channel' = 'cross-level' is invalid: allowed is the channel it is read "
                                         "as, 'level'") as exc:
        read_psd_table(path, channel="level")
    assert "\n" not in str(exc.value)
    with pytest.raises(InputError, match="'# channel' = 'roll' is invalid: allowed is one of level, alignment, "
                                         "cross-level, gauge"):
        read_psd_table(_table(tmp_path, "roll.csv", "roll"))
    with pytest.raises(ConfigError, match="channel = 'twist' is invalid"):
        read_psd_table(_table(tmp_path, "ok.csv"), channel="twist")
    with pytest.raises(ConfigError, match="track.channel = 'twist'"):
        TabulatedSpectrum(W, ORE_LOW.spatial_psd(W), channel="twist")


@pytest.mark.parametrize("column", list(ANGLE_PSD_COLUMNS))
@pytest.mark.parametrize("channel", [None, "cross-level", "level"])
def test_an_angle_psd_column_is_refused_naming_field_value_unit_and_allowed(tmp_path, column, channel):
    path = _table(tmp_path, "angle.csv", channel, column)
    with pytest.raises(InputError) as exc:
        read_psd_table(path)
    text = str(exc.value)
    field = "PSD column" + ("" if channel is None else f" of the {channel} channel")
    assert f"{field} = '{column}' is invalid: allowed is a length PSD column (" in text
    assert all(c in text for c in PSD_UNITS) and "\n" not in text
    if channel in (None, "cross-level"):
        assert "height difference z_L - z_R in m: an angle spectrum times (2b)^2 (b = 0.75 m" in text
    else:
        assert "the level channel is a length in m" in text


def test_a_written_table_states_its_channel_and_reads_back(tmp_path):
    for channel in CHANNELS:
        text = psd_table_text(W, ORE_LOW.spatial_psd(W), unit="mm2-per-cycle", convention="one-sided", channel=channel)
        assert text.splitlines()[2] == f"# channel = {channel}"
        path = tmp_path / f"{channel}.csv"
        path.write_text(text)
        t = read_psd_table(path)
        assert t.channel == channel
        np.testing.assert_allclose(t.psd, ORE_LOW.spatial_psd(W), rtol=1e-14)
    assert "# channel" not in psd_table_text(W, ORE_LOW.spatial_psd(W))


def test_the_vertical_runs_psd_file_and_track_show_read_a_table_as_their_channel(tmp_path, capsys):
    _table(tmp_path, "al.csv", "alignment")
    config = tmp_path / "coach.toml"
    config.write_text('[track]\npsd_file = "al.csv"\n')
    with pytest.raises(InputError, match="allowed is the channel it is read as, 'level'"):
        load_config(config)
    _table(tmp_path, "lv.csv", "level")
    config.write_text('[track]\npsd_file = "lv.csv"\n')
    assert load_config(config).track.channel == "level"
    path = str(tmp_path / "al.csv")
    code = run_main(cli, ["track", "show", path, "--channel", "alignment", "--json"])
    out, err = capsys.readouterr()
    assert code == 0, err
    code = run_main(cli, ["track", "show", path, "--channel", "gauge"])
    out, err = capsys.readouterr()
    assert code == 2 and err.count("\n") == 1 and "'gauge'" in err
