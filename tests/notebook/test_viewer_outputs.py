"""What the viewer leaves in a saved notebook and how the page reaches it (issue 11).

* a PNG picture of the scene, drawn without a browser, in the static scene's output (under
  its iframe and as ``image/png``) and in the live view's output;
* the live view's address through the Jupyter server (jupyter-server-proxy) or direct;
* sliders by one degree with a number box; one message for every missing value.
"""

import base64
import io
import json
import urllib.request

import numpy as np
import pytest
import sympy
from IPython.core.formatters import DisplayFormatter
from PIL import Image

import symoro as sm
from symoro.notebook.scene import X_COLOR, Y_COLOR, Z_COLOR, missing_symbols
from symoro.notebook.server import MeshcatServer, jupyter_base_url, viewer_url
from symoro.notebook.viewer import REVOLUTE_STEP, MissingValuesError, RobotViewer, ViewerError
from symoro.runtime import MissingValueError


def _rgb(png: bytes) -> np.ndarray:
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB"), dtype=int)


def _near(rgb: np.ndarray, color: int, tolerance: int = 40) -> int:
    target = np.array([(color >> 16) & 255, (color >> 8) & 255, color & 255])
    return int((np.abs(rgb - target).max(axis=-1) < tolerance).sum())


@pytest.fixture(scope="module")
def rx90():
    return RobotViewer(sm.robots.load("rx90"), sm.robots.values("rx90"),
                       q={"th2": 0.5, "th3": -0.9, "th5": 0.7})


def test_snapshot_is_a_small_deterministic_picture_of_the_triads(rx90):
    png = rx90.snapshot_png()
    assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) < 60_000
    assert png == rx90.scene.snapshot_png(rx90.q)  # same scene, same bytes
    assert b"Software" not in png and b"tEXt" not in png  # no metadata chunk
    rgb = _rgb(png)
    assert rgb.shape == (336, 448, 3)
    for color in (X_COLOR, Y_COLOR, Z_COLOR):  # the axes are drawn in their colours
        assert _near(rgb, color) > 50, hex(color)


def test_snapshot_follows_the_configuration():
    viewer = RobotViewer(sm.robots.load("rx90"), sm.robots.values("rx90"))
    before = _rgb(viewer.snapshot_png())
    viewer.set_configuration({"th2": 1.0, "th3": 0.5})
    after = _rgb(viewer.snapshot_png())
    assert (np.abs(before - after).max(axis=-1) > 30).sum() > 500


@pytest.mark.parametrize("name", ["stanford", "sr400", "akr3000"])
def test_snapshot_of_prismatic_and_closed_loop_robots(name):
    viewer = RobotViewer(sm.robots.load(name), sm.robots.values(name))
    rgb = _rgb(viewer.snapshot_png())
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 20  # not a blank picture
    assert _near(rgb, Z_COLOR) > 30


def test_static_output_has_the_picture_under_the_iframe_and_as_png(rx90):
    output = rx90.render_static(height=400)
    data, _ = DisplayFormatter().format(output)
    assert set(data) == {"text/plain", "text/html", "image/png"}
    assert data["text/plain"] == "<RobotViewer scene of 'RX90'>"
    png = data["image/png"]  # bytes here; the kernel sends them base64-encoded
    assert png == rx90.snapshot_png()
    html = data["text/html"]
    img = html.index('<img class="symoro-snapshot"')
    assert html.index(f'src="data:image/png;base64,{base64.b64encode(png).decode()}"') > img
    assert img < html.index("<iframe srcdoc=")  # the iframe comes later: drawn on top
    assert html.count("grid-area: 1 / 1") == 2


def test_live_view_output_has_the_picture_beside_the_widget(rx90):
    widget = rx90.show(connection="direct")
    try:
        bundle = widget._repr_mimebundle_()
        assert "application/vnd.jupyter.widget-view+json" in bundle
        assert base64.b64decode(bundle["image/png"]) == rx90.snapshot_png()
        assert bundle["text/plain"].startswith("<RobotViewer live view of 'RX90'")
        frame = widget.children[0].children[0].value  # saved in the widget state too
        assert frame.index('<img class="symoro-snapshot"') < frame.index("<iframe")
        assert base64.b64encode(rx90.snapshot_png()).decode() in frame
    finally:
        rx90.close()


def test_sliders_move_by_less_than_a_degree_and_have_a_number_box():
    viewer = RobotViewer(sm.robots.load("stanford"), sm.robots.values("stanford"))
    rows = viewer.sliders().children
    assert len(rows) == 6 and all("symoro-joint" in row._dom_classes for row in rows)
    slider, box = rows[0].children
    assert viewer.joint_step("th1") == REVOLUTE_STEP < np.pi / 180 and not slider.readout
    # an integer slider counting steps: the page cannot add rounding noise to the value
    assert (slider.min, slider.max) == (-3142, 3142) and slider.step == 1
    assert (box.min, box.max) == (pytest.approx(-3.142), pytest.approx(3.142))
    assert slider.layout.min_width == "360px" and rows[0].layout.width == "100%"
    box.value = 0.25  # typed in the box: the slider and the robot follow
    assert slider.value == 250 and viewer.q["th1"] == 0.25
    slider.value = 729  # dragged: the box shows the value in rad, rounded to the step
    assert box.value == 0.729 and viewer.q["th1"] == 0.729
    viewer.set_configuration({"th1": -0.5})
    assert box.value == -0.5 and slider.value == -500
    step = viewer.joint_step("r3")
    assert step <= viewer.scene.size / 500 < 10 * step
    assert np.log10(step) == pytest.approx(round(np.log10(step)))
    assert viewer.joint_values["r3"].max >= viewer.scene.size


def test_missing_values_are_named_in_one_message_without_traceback():
    with pytest.raises(MissingValuesError) as caught:
        RobotViewer(sm.robots.load("rx90"))
    error = caught.value
    assert isinstance(error, ViewerError) and error.lengths == ["D3", "RL4"]
    assert isinstance(error, MissingValueError)  # the one exception for a missing number
    assert "D3, RL4" in str(error) and "default_length=1.0" in str(error)
    rendered = error._render_traceback_()  # IPython shows this instead of a traceback
    assert len(rendered) == 1 and "D3, RL4" in rendered[0] and "File" not in rendered[0]


def test_default_length_draws_missing_lengths_as_one():
    viewer = RobotViewer(sm.robots.load("rx90"), default_length=1.0)
    T = viewer.frame_transforms()
    assert np.allclose(T[3][:3, 3], [1.0, 0.0, 0.0])  # d3 = D3 = 1 along x2 at q = 0
    given = RobotViewer(sm.robots.load("rx90"), {"D3": 0.45}, default_length=1.0)
    assert given.frame_transforms()[3][0, 3] == pytest.approx(0.45)  # given values win


def test_angles_are_not_defaulted():
    alpha = sympy.Symbol("A2")
    robot = sm.Robot.from_table("tilted", sigma=[0, 0], alpha=[0, alpha], d=[0, sympy.Symbol("L")])
    assert missing_symbols(robot, {}) == (["L"], ["A2"])
    with pytest.raises(MissingValuesError, match="length.s. L and the angle.s. A2.*angles are "
                                                 "still needed"):
        RobotViewer(robot)
    with pytest.raises(MissingValuesError, match="for the angle.s. A2. Pass them") as caught:
        RobotViewer(robot, default_length=1.0)
    assert "default_length" not in str(caught.value)
    assert RobotViewer(robot, {"A2": 0.3}, default_length=1.0).values == {"A2": 0.3}


def test_proxy_and_direct_addresses(monkeypatch, tmp_path):
    direct = "http://127.0.0.1:7003/static/"
    for name in ("SYMORO_VIEWER_BASE_URL", "JUPYTERHUB_SERVICE_PREFIX", "JPY_PARENT_PID",
                 "SYMORO_VIEWER_CONNECTION"):
        monkeypatch.delenv(name, raising=False)
    assert jupyter_base_url() is None
    assert viewer_url(direct) == direct  # auto, outside a Jupyter server
    assert viewer_url(direct, "proxy") == "/proxy/7003/static/"
    monkeypatch.setenv("JUPYTERHUB_SERVICE_PREFIX", "/user/ana/")
    assert viewer_url(direct) == "/user/ana/proxy/7003/static/"
    assert viewer_url(direct, "direct") == direct
    monkeypatch.setenv("SYMORO_VIEWER_CONNECTION", "direct")
    assert viewer_url(direct) == direct
    monkeypatch.setenv("SYMORO_VIEWER_CONNECTION", "tunnel")
    with pytest.raises(ViewerError, match="one of auto, proxy, direct, got 'tunnel'"):
        viewer_url(direct)
    # the single-user server that started the kernel: its runtime file has the base URL
    monkeypatch.delenv("JUPYTERHUB_SERVICE_PREFIX")
    monkeypatch.delenv("SYMORO_VIEWER_CONNECTION")
    monkeypatch.setenv("JUPYTER_RUNTIME_DIR", str(tmp_path))
    monkeypatch.setenv("JPY_PARENT_PID", "4242")
    (tmp_path / "jpserver-4242.json").write_text(json.dumps({"base_url": "/lab-a/"}))
    assert jupyter_base_url() == "/lab-a/"
    assert viewer_url(direct) == "/lab-a/proxy/7003/static/"


def test_the_served_page_opens_its_websocket_next_to_itself():
    server = MeshcatServer()
    try:
        with urllib.request.urlopen(server.web_url, timeout=10) as response:
            page = response.read().decode()
        with urllib.request.urlopen(server.web_url + "index.html", timeout=10) as response:
            assert response.read().decode() == page
        assert "location.pathname" in page and 'src="main.min.js"' in page
        with urllib.request.urlopen(server.web_url + "main.min.js", timeout=10) as response:
            assert b"MeshCat" in response.read(2_000_000)
    finally:
        server.close()
