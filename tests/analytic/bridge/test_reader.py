"""Reading a bridge file: the section model calibrated per mode, the crowd per span, the
[synchrony] and [response] inputs, and every bad value named by its key."""

import math
from pathlib import Path

import pytest

import sdesim
from analytic import ParameterError, read_bridge, read_bridge_file, read_modes

EXAMPLES = Path(sdesim.__file__).parent / "examples"
EXAMPLE = EXAMPLES / "millennium_central.toml"
MODES = EXAMPLES / "millennium.toml"


def test_example_reads_and_is_calibrated_to_0_48_hz():
    br = read_bridge(EXAMPLE)
    assert br.model.omega / (2 * math.pi) == pytest.approx(0.48, rel=1e-10)
    assert "cables.length_m" in br.calibrated
    # damping ratio round trip: eta = 2 zeta omega
    assert br.model.eta == pytest.approx(2 * 0.007 * br.model.omega, rel=1e-12)
    assert br.Omega == pytest.approx(2 * math.pi * 0.96)


def test_bad_files(tmp_path):
    with pytest.raises(ParameterError, match="does not exist"):
        read_bridge(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("x = ")
    with pytest.raises(ParameterError, match="not valid TOML"):
        read_bridge(bad)
    text = EXAMPLE.read_text().replace("mass_kg_per_m = 2000.0", "")
    (tmp_path / "m.toml").write_text(text)
    with pytest.raises(ParameterError, match="deck.mass_kg_per_m"):
        read_bridge(tmp_path / "m.toml")
    (tmp_path / "neg.toml").write_text(
        EXAMPLE.read_text().replace("damping_ratio = 0.007", "damping_ratio = -1")
    )
    with pytest.raises(ParameterError, match="damping_ratio"):
        read_bridge(tmp_path / "neg.toml")


def test_modes_are_read_with_their_own_crowd_span_and_sources():
    modes = read_modes(MODES)
    assert [m.mode for m in modes] == [
        "north span L1",
        "centre span L1",
        "centre span L2",
        "south span L1",
    ]
    north = modes[0]
    assert north.model.omega / (2 * math.pi) == pytest.approx(1.0297018197872316, rel=1e-10)
    assert north.model.N_p == 161 and north.model.L == 81.0
    # the section's mass per metre follows from the modal mass of a sine mode
    assert north.model.M == pytest.approx(113000.0 / (0.5 * 81.0))
    assert "modes[1].damping_ratio" in modes[1].unsourced
    assert "modes[0].span_m" not in north.unsourced and "modes[0].pedestrians" in north.sources
    with pytest.raises(ParameterError, match="mode = .west span. is not in"):
        read_bridge(MODES, "west span")


@pytest.mark.parametrize(
    "edit,key",
    [
        (("frequency_hz = 0.48\n", ""), "modes[1].frequency_hz"),
        (('shape = "sine"\n', 'shape = "cosine"\n'), "modes[0].shape"),
        (("damping_ratio = 0.007\n", "damping_ratio = 1.5\n"), "modes[1].damping_ratio"),
        (('name = "centre span L2"', 'name = "centre span L1"'), "used twice"),
        (("[crowd]\n", '[crowd]\nwalker_model = "hof"\n'), "crowd.walker_model"),
        (("[sources]\n", "[walkers]\ngait_frequency_hz = -1.0\n[sources]\n"), "walkers.gait"),
    ],
)
def test_bad_modes_name_the_key(tmp_path, edit, key):
    text = MODES.read_text().replace(*edit, 1)
    f = tmp_path / "bad.toml"
    f.write_text(text)
    with pytest.raises(ParameterError, match=key.replace("[", r"\[").replace("]", r"\]")):
        read_modes(f)


def test_the_synchrony_and_response_tables_are_read_and_checked(tmp_path):
    f = read_bridge_file(MODES)
    s = f.synchrony
    assert s is not None and s.mode == "north span L1" and s.G_n == 30.0
    assert (s.paths, s.t_end_s, s.dt_s, s.pedestrians, s.mean_rad_s) == (
        16,
        400.0,
        0.02,
        None,
        None,
    )
    r = f.response
    assert (r.gamma, r.sync_amplitude_mm, r.t_end_s, r.paths, r.pedestrians) == (
        0.5,
        10.0,
        600.0,
        512,
        None,
    )
    for edit, key in (
        (('mode = "north span L1"\nG_n', 'mode = "west"\nG_n'), "synchrony.mode = 'west'"),
        (("G_n = 30.0", "G_n = -1"), "synchrony.G_n"),
        (("G_n = 30.0", "G = 30.0"), "synchrony.G is not a known key"),
        (("paths = 16", "paths = 16\npedestrians = [20, 10]"), "synchrony.pedestrians"),
        (("sync_amplitude_mm = 10.0", "sync_amplitude_mm = 0"), "response.sync_amplitude_mm"),
    ):
        bad = tmp_path / "bad.toml"
        bad.write_text(MODES.read_text().replace(*edit, 1))
        with pytest.raises(ParameterError, match=key.replace(".", r"\.")):
            read_bridge_file(bad)


def test_the_file_picks_a_mode_by_name():
    f = read_bridge_file(MODES)
    assert f.mode().mode == "north span L1" and f.mode("south span L1").pedestrians == 640
    with pytest.raises(ParameterError, match="mode = 'x' is not in"):
        f.mode("x")


def test_the_walker_model_and_the_walkers_laws_are_read():
    b = read_bridge(EXAMPLES / "bridges" / "millennium_north.toml")
    assert b.walker_model == "constant-k" and b.crowd_mode().walkers is None
    assert b.walkers.gait_frequency_hz.sd == 0.065
    assert "MacDougall" in b.walkers.gait_frequency_hz.source  # the file's own source text
    # a file without [walkers]: the defaults, each listed as UNSOURCED with its value
    f = read_bridge_file(MODES)
    assert "walkers.mass_kg" in f.unsourced and f.defaults["walkers.mass_kg"] == 76.9
    assert f.defaults["crowd.walker_model"] == "constant-k"


BIG = "1" * 401  # an integer far beyond a float's range (1.8e308)


@pytest.mark.parametrize(
    "edit,key",
    [
        (("width_m = 4.0", f"width_m = {BIG}"), "deck.width_m"),
        (("span_m = 144.0", f"span_m = -{BIG}"), "modes[1].span_m"),
        (("pedestrians = 161", f"pedestrians = {BIG}"), "modes[0].pedestrians"),
        (("gammas = [0.1,", f"gammas = [{BIG}, 0.1,"), "analysis.gammas"),
        (("[sources]\n", f"[walkers]\nmass_kg = {BIG}\n[sources]\n"), "walkers.mass_kg"),
        (("name = ", f"g_m_per_s2 = {BIG}\nname = "), "g_m_per_s2"),
        (("G_n = ", f"G_n = {BIG}\nold_G_n = "), "synchrony.G_n"),
        (("sync_amplitude_mm = 10.0", f"sync_amplitude_mm = {BIG}"), "response.sync_amplitude"),
        (("paths = 512", f"paths = {BIG}"), "response.paths"),
    ],
)
def test_a_number_too_large_for_a_float_is_refused_naming_its_key(tmp_path, edit, key):
    text = MODES.read_text()
    assert edit[0] in text, edit[0]
    f = tmp_path / "big.toml"
    f.write_text(text.replace(*edit, 1).replace("old_G_n", "# old_G_n"))
    with pytest.raises(ParameterError, match=key.replace("[", r"\[").replace("]", r"\]")) as err:
        read_bridge_file(f)
    msg = str(err.value)
    assert "too large for a float" in msg and "\n" not in msg and len(msg) < 300, msg
