"""Chapter 4 figures are written as PNG files."""

from auv_cosim.components.guidance.chapter4_figures import draw_all


def test_draw_all_writes_every_figure(tmp_path):
    paths = draw_all(tmp_path / "figs")
    names = sorted(p.name for p in paths)
    assert len(names) == 15 and "mission_path.png" in names
    for thesis_figure in ("4_1", "4_2", "4_3", "4_4", "4_5", "4_6", "4_7", "4_8", "4_11", "4_12", "4_13", "4_14", "4_15", "4_16"):
        assert any(f"fig_{thesis_figure}_" in name for name in names)
    for path in paths:
        data = path.read_bytes()
        assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 20_000
