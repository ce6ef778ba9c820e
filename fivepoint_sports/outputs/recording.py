"""Rerun recordings (``.rrd``) of a calibration run, frame by frame (CONVENTIONS.md, "Rerun
recording").

::

    with Recording("run.rrd", court) as rec:
        for i, (t, image) in enumerate(frames):
            rec.log_frame(index=i, time_s=t, image=image, result=calibrate_image(image, court))

Timelines ``frame`` (sequence, always) and ``time`` (duration, when ``time_s`` is given); the
entity paths are fixed by CONVENTIONS.md:

``birdseye/...`` (2-D, court metres X/Y, shown mirrored in y: the far side at the top)
    ``court`` the court lines (static); per frame Chen's construction (see
    :func:`.chen_geometry`): ``G_prime``, ``P0``, ``P1``, ``L2``, and ``Pe``, ``E_prime``,
    ``L3`` from the measured off-plane point or, without one, the court's off-plane point
    through the camera (labelled predicted, in another colour); ``footprint`` the image outline
    on the ground.
``image`` (2-D, pixels)
    the frame (JPEG, stored once), ``image/keypoints`` the keypoints found (reference points in
    another colour), ``image/court`` the court and its objects drawn back with the camera,
    through its lens, clipped to the frame.
``world/...`` (3-D, court metres, Z up)
    ``court``, ``objects`` and ``reference_points`` (static); ``camera`` the camera pose
    (``Transform3D``) and ``camera/image`` its ``Pinhole`` (the frame in the frustum too with
    ``frustum_image``).
``plots/...``
    ``focal_px``, ``pan_deg``, ``tilt_deg``, ``roll_deg``, ``cam_x``, ``cam_y``, ``cam_z``,
    ``reproj_rms_px``, ``confidence`` (``Scalars``), one plot per quantity (the last two
    share one); ``plots/<name>/low`` and ``/high``
    its error band (the value -+ one standard deviation of ``FrameResult.std``), where the
    result has one. CONVENTIONS.md does not list the position and the bands; they are
    additions.
``status``
    a text log line per frame (its file and frame, ``ok``, ``no_fit``, ...).

Per-frame entities that do not apply to a frame (no off-plane point, a failed frame) are cleared
with ``rr.Clear`` so that the viewer does not keep showing a previous frame's values.

The ``.rrd`` file is the product.  ``spawn`` (a native viewer window) and ``serve`` (a web
viewer in the browser) are best-effort extras: they need the ``rerun`` command line tool (and,
for ``spawn``, a display), warn and carry on when they cannot start, and only ever listen on
127.0.0.1.
"""

from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
import warnings
from pathlib import Path
from types import TracebackType
from typing import TYPE_CHECKING, Any
from urllib.parse import quote

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

from ..camera import Camera
from ..courts.model import Court
from ..frames.result import CAMERA_STATUSES
from .construction import chen_geometry, ground_footprint, predicted_reference, segment_through
from .drawn_court import object_polylines, project_polylines
from .viewer import grpc_url, port_open, stop_process_group, wait_for_port

if TYPE_CHECKING:  # a record is only read here
    from ..frames.result import FrameRecord

# -- entity paths (CONVENTIONS.md: fixed) -----------------------------------------------------
BIRDSEYE = "birdseye"
BIRDSEYE_COURT = "birdseye/court"
G_PRIME = "birdseye/G_prime"
P0 = "birdseye/P0"
P1 = "birdseye/P1"
PE = "birdseye/Pe"
E_PRIME = "birdseye/E_prime"
L2 = "birdseye/L2"
L3 = "birdseye/L3"
FOOTPRINT = "birdseye/footprint"
IMAGE = "image"
IMAGE_KEYPOINTS = "image/keypoints"
IMAGE_COURT = "image/court"
WORLD = "world"
WORLD_COURT = "world/court"
WORLD_OBJECTS = "world/objects"
WORLD_REFERENCES = "world/reference_points"
WORLD_CAMERA = "world/camera"
WORLD_PINHOLE = "world/camera/image"
PLOTS = "plots"
PLOT_NAMES = ("focal_px", "pan_deg", "tilt_deg", "roll_deg", "cam_x", "cam_y", "cam_z",
              "reproj_rms_px", "confidence")
#: one plot per quantity: (title, series)
PLOT_PANELS = (("focal length (px)", ("focal_px",)),
               ("pan red, tilt green, roll blue (deg)", ("pan_deg", "tilt_deg", "roll_deg")),
               ("position x red, y green, z blue (m)", ("cam_x", "cam_y", "cam_z")),
               ("reprojection error (px) yellow, confidence (0-1) cyan",
                ("reproj_rms_px", "confidence")))
#: a series' error band, the value -+ one std: ``plots/<name>/low`` and ``plots/<name>/high``
BAND = ("low", "high")
STATUS = "status"

# -- colours (RGB) ----------------------------------------------------------------------------
COURT_RGB = (235, 235, 235)
OBJECT_RGB = (255, 170, 60)
KEYPOINT_RGB = (60, 220, 60)
REFERENCE_RGB = (255, 60, 220)
PROJECTED_COURT_RGB = (0, 255, 0)
PROJECTED_OBJECT_RGB = (255, 170, 60)
G_PRIME_RGB = (255, 60, 60)
P0_RGB = (255, 230, 0)
P1_RGB = (255, 140, 0)
L2_RGB = (255, 200, 0)
PE_RGB = (0, 220, 255)
E_PRIME_RGB = (255, 60, 220)
L3_RGB = (0, 200, 255)
FOOTPRINT_RGB = (80, 255, 120)
#: Pe, E' and L3 predicted from the court's off-plane point (none was measured)
PREDICTED_RGB = (150, 150, 200)
#: the plots' series colours; an error band is its series' colour, fainter
SERIES_RGB = {"focal_px": (230, 230, 230), "pan_deg": (255, 90, 90), "tilt_deg": (90, 220, 90),
              "roll_deg": (90, 150, 255), "cam_x": (255, 90, 90), "cam_y": (90, 220, 90),
              "cam_z": (90, 150, 255), "reproj_rms_px": (255, 200, 0),
              "confidence": (0, 220, 255)}

def default_blueprint(court: Court | None = None) -> rrb.Blueprint:
    """Viewer layout, a dashboard: the image over one plot per quantity (its error band a
    fainter line on each side; series named in the panel's title, no legend) on the left; the
    bird's-eye view (far side at the top, as the court diagram; framed on ``court`` and its
    surroundings, where the broadcast cameras stand) and the 3-D view on the right."""
    plots = [rrb.TimeSeriesView(origin=PLOTS, name=title,
                                contents=[f"{PLOTS}/{n}/**" for n in names],
                                plot_legend=rrb.PlotLegend(visible=False))
             for title, names in PLOT_PANELS]
    bounds = None
    if court is not None:  # in the view's y, the court's mirrored
        half = 0.75 * max(court.length, court.width) + 10.0
        bounds = rrb.VisualBounds2D(x_range=[-half, half], y_range=[-half, half])
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Vertical(
                rrb.Spatial2DView(origin=IMAGE, name="image"),
                rrb.Grid(*plots, grid_columns=2),
                row_shares=[3, 2],
            ),
            rrb.Vertical(
                rrb.Spatial2DView(origin="/", contents=[f"{BIRDSEYE}/**"], visual_bounds=bounds,
                                  name="bird's-eye (court m)"),
                rrb.Spatial3DView(origin=WORLD, name="world"),
            ),
        ),
        collapse_panels=True,
    )


class Recording:
    """A ``.rrd`` recording of a calibration run (see the module docstring for the entities).

    Parameters
    ----------
    path : str or Path
        The ``.rrd`` file to write (overwritten).
    court : Court
        The court model calibrated against.
    application_id : str
        Rerun application id (``fivepoint``).
    recording_id : str, optional
        Rerun recording id (random by default); recordings with the same application and
        recording ids merge in the viewer.
    spawn : bool
        Also stream to a native viewer window: ``rerun --bind 127.0.0.1 --port spawn_port``
        (an already running viewer on that port is reused).  Needs the ``rerun`` command and a
        display; otherwise warns and records to the file only.  The viewer stays open after the
        recording is closed (close its window).
    serve : bool
        Also stream to a web viewer: ``rerun --serve-web --bind 127.0.0.1 --port serve_port
        --web-viewer-port web_port`` hosts a gRPC proxy and the web viewer on localhost only;
        open ``http://127.0.0.1:<web_port>`` (:attr:`web_url`).  Needs the ``rerun`` command;
        otherwise warns.  The server is stopped by :meth:`close` unless ``keep_server``.
        (``rr.serve_grpc``/``rr.serve_web_viewer`` are not used: in rerun-sdk 0.41 they bind
        every interface, 0.0.0.0, with no option to narrow it.)
    jpeg_quality : int
        JPEG quality of the logged frames.
    frustum_image : bool
        Also log each frame at ``world/camera/image`` so that the 3-D view shows it in the
        camera frustum (doubles the image bytes in the file).
    footprint_depth_m : float, optional
        The footprint is cut at this camera depth (m); default the camera's distance to the
        court centre plus twice the court length.
    line_step_m : float
        Sampling step of curved court lines (m).
    blueprint : bool
        Store a default viewer layout (:func:`default_blueprint`) in the file.
    """

    def __init__(
        self,
        path: str | os.PathLike[str],
        court: Court,
        application_id: str = "fivepoint",
        *,
        recording_id: str | None = None,
        spawn: bool = False,
        serve: bool = False,
        spawn_port: int = 9876,
        serve_port: int = 9877,
        web_port: int = 9090,
        keep_server: bool = False,
        jpeg_quality: int = 75,
        frustum_image: bool = False,
        footprint_depth_m: float | None = None,
        line_step_m: float = 0.25,
        blueprint: bool = True,
    ) -> None:
        self.path = Path(path)
        self.court = court
        self.jpeg_quality = int(jpeg_quality)
        self.frustum_image = frustum_image
        self.footprint_depth_m = footprint_depth_m
        self.keep_server = keep_server
        self.web_url: str | None = None
        self.viewer_url: str | None = None
        self._server: subprocess.Popen | None = None
        self._closed = False
        self._live: set[str] = set()
        self._position = 0  # of the next frame written, in the run
        self._frustum_image_shown = False  # the frame is in the frustum now
        self._court_polys = court.polylines(line_step_m)
        self._object_polys = object_polylines(court, line_step_m)
        self._point_radius = 0.006 * max(court.length, court.width)

        self.rec = rr.RecordingStream(application_id, recording_id=recording_id)
        # the conventions' timelines only (no wall-clock `log_time` / `log_tick`)
        self.rec.set_log_time_enabled(False)
        self.rec.set_log_tick_enabled(False)
        sinks: list[Any] = [rr.FileSink(str(self.path))]
        if spawn:
            sink = self._start_viewer("spawn", spawn_port, web_port)
            if sink is not None:
                sinks.append(sink)
        if serve:
            sink = self._start_viewer("serve", serve_port, web_port)
            if sink is not None:
                sinks.append(sink)
        try:
            self.rec.set_sinks(*sinks,
                               default_blueprint=default_blueprint(court) if blueprint else None)
        except Exception:  # e.g. the file cannot be created: no server left behind
            self._stop_server()
            raise
        self._log_static()

    # -- context manager ----------------------------------------------------------------------
    def __enter__(self) -> Recording:
        return self

    def __exit__(self, exc_type: type[BaseException] | None, exc: BaseException | None,
                 tb: TracebackType | None) -> None:
        self.close()

    def close(self) -> None:
        """Flush and finish the file (idempotent); stop the web server unless ``keep_server``."""
        if self._closed:
            return
        self._closed = True
        try:
            self.rec.flush(timeout_sec=10.0)
        except Exception as exc:  # a viewer that went away: the file sink is unaffected
            warnings.warn(f"rerun: flushing to the viewer failed ({exc}); the file is complete",
                          RuntimeWarning, stacklevel=2)
        self.rec.disconnect()
        if self._server is not None and not self.keep_server:
            self._stop_server()

    # -- viewers ------------------------------------------------------------------------------
    def _start_viewer(self, mode: str, port: int, web_port: int) -> Any | None:
        """A GrpcSink to a localhost viewer (``spawn``) or web server (``serve``) on ``port``,
        started with the ``rerun`` command if nothing listens there yet; ``None`` (and a
        warning) when that is not possible."""
        def give_up(why: str) -> None:
            warnings.warn(f"rerun: cannot {mode} a viewer ({why}); recording to "
                          f"{self.path} only", RuntimeWarning, stacklevel=3)

        exe = shutil.which("rerun")
        if not port_open(port):
            if exe is None:
                give_up("the `rerun` command is not on PATH")
                return None
            if mode == "spawn" and sys.platform.startswith("linux") and not (
                    os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
                give_up("no display")
                return None
            args = [exe, "--bind", "127.0.0.1", "--port", str(port)]
            if mode == "serve":
                args += ["--serve-web", "--web-viewer-port", str(web_port)]
            try:
                # a session of its own: the `rerun` launcher runs the viewer binary as a child,
                # and the whole group is stopped together (by this process group id only)
                proc = subprocess.Popen(args, stdin=subprocess.DEVNULL,
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                        start_new_session=True,
                                        env={**os.environ, "RERUN_APP_ONLY": "true"})
            except OSError as exc:
                give_up(str(exc))
                return None
            if not wait_for_port(port, proc, 15.0):
                give_up(f"it did not start listening on 127.0.0.1:{port}")
                stop_process_group(proc)
                return None
            if mode == "serve":
                self._server = proc
        url = grpc_url(port)
        if mode == "serve":
            self.web_url = f"http://127.0.0.1:{web_port}/?url={quote(url, safe='')}"
            print(f"rerun web viewer: {self.web_url}", file=sys.stderr)
        else:
            self.viewer_url = url
        return rr.GrpcSink(url)

    def _stop_server(self) -> None:
        if self._server is not None:
            stop_process_group(self._server)
            self._server = None

    # -- static content -----------------------------------------------------------------------
    def _log_static(self) -> None:
        rec, court = self.rec, self.court
        rec.log(WORLD, rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        # the bird's-eye values are court metres; shown mirrored in y, rerun's 2-D y pointing
        # down, so that the far side is at the top and the main camera at the bottom
        rec.log(BIRDSEYE, rr.Transform3D(scale=[1.0, -1.0, 1.0]), static=True)
        for name in PLOT_NAMES:
            colour = SERIES_RGB[name]
            rec.log(f"{PLOTS}/{name}", rr.SeriesLines(colors=colour, names=name, widths=2.0),
                    static=True)
            faint = tuple(int(0.45 * c) for c in colour)
            for side in BAND:
                rec.log(f"{PLOTS}/{name}/{side}",
                        rr.SeriesLines(colors=faint, names=f"{name} {side}", widths=1.0),
                        static=True)
        rec.log(BIRDSEYE_COURT, rr.LineStrips2D([p[:, :2] for p in self._court_polys],
                                                colors=COURT_RGB,
                                                radii=rr.components.Radius.ui_points(1.0)),
                static=True)
        rec.log(WORLD_COURT, rr.LineStrips3D(self._court_polys, colors=COURT_RGB,
                                             radii=rr.components.Radius.ui_points(1.0)),
                static=True)
        if self._object_polys:
            rec.log(WORLD_OBJECTS, rr.LineStrips3D(self._object_polys, colors=OBJECT_RGB,
                                                   radii=rr.components.Radius.ui_points(1.5)),
                    static=True)
        refs = court.off_plane_points
        if refs:
            rec.log(WORLD_REFERENCES, rr.Points3D(np.array(list(refs.values()), float),
                                                  labels=list(refs), colors=REFERENCE_RGB,
                                                  radii=rr.components.Radius.ui_points(4.0)),
                    static=True)

    # -- per frame ----------------------------------------------------------------------------
    def write(self, record: FrameRecord, image: np.ndarray | None = None) -> None:
        """Log a run's frame from its record (a sink of the run, as the CSV is) at its position
        in the run, so that the ``frame`` timeline runs over the whole batch (stills, folders,
        several clips), its status line naming its file and its frame there; an input that
        gave no frame is not logged."""
        if not record.error:
            label = f"{Path(record.source).name} frame {record.frame}"
            self.log_frame(self._position, record.time_s, image, record, record.image_size,
                           label=label)
            self._position += 1

    def log_frame(self, index: int, time_s: float | None = None, image: np.ndarray | None = None,
                  result: Any = None, image_size: tuple[int, int] | None = None,
                  label: str | None = None) -> None:
        """Log one frame at ``frame = index`` (and ``time = time_s`` seconds when given), its
        status line starting with ``label`` (default ``frame <index>``).

        ``image`` is the frame, BGR (H, W, 3) or grey (H, W) uint8, or ``None``; ``result`` a
        :class:`~fivepoint_sports.frames.result.FrameResult` or ``FrameRecord`` (anything with
        their ``status``, ``camera``, ``keypoints``, ``reference_points`` and ``reproj_rms_px``,
        and optionally ``std``), or ``None``.
        A frame is drawn as calibrated when its status is ``ok`` or ``uncertain`` and it has a
        camera (its status line says which); otherwise
        only the image (and the status) is logged and the per-frame geometry is cleared.
        ``image_size`` (w, h) is only needed without an image (default: twice the principal
        point).
        """
        if self._closed:
            raise RuntimeError("the recording is closed")
        rec = self.rec
        rec.set_time("frame", sequence=int(index))
        if time_s is not None and math.isfinite(time_s):
            rec.set_time("time", duration=float(time_s))
        else:
            rec.disable_timeline("time")
        logged: set[str] = set()

        def log(path: str, *archetypes: Any) -> None:
            rec.log(path, *archetypes)
            logged.add(path)

        status = "none" if result is None else str(getattr(result, "status", "none"))
        camera: Camera | None = getattr(result, "camera", None)
        ok = status in CAMERA_STATUSES and camera is not None  # uncertain ones drawn too
        rec.log(STATUS, rr.TextLog(f"{label or f'frame {index}'}: {status}"
                                   + (f" ({result.method})" if ok and getattr(result, "method", "")
                                      else ""),
                                   level="INFO" if status == "ok" else "WARN"))

        encoded = None
        if image is not None:
            image = np.asarray(image)
            if image.dtype != np.uint8 or image.ndim not in (2, 3) or (
                    image.ndim == 3 and image.shape[2] != 3):
                raise ValueError("`image` must be a BGR (H, W, 3) or grey (H, W) uint8 array, "
                                 f"got {image.dtype} {image.shape}")
            rgb = np.ascontiguousarray(image[..., ::-1] if image.ndim == 3 else image)
            encoded = rr.Image(rgb).compress(jpeg_quality=self.jpeg_quality)
            log(IMAGE, encoded)
            image_size = (image.shape[1], image.shape[0])

        if ok:
            assert camera is not None
            if image_size is None:
                cx, cy = camera.principal_point
                image_size = (max(1, round(2 * cx)), max(1, round(2 * cy)))
            self._log_calibrated(log, camera, result, image_size, encoded)

        for path in sorted(self._live - logged):  # each entity logged, the camera's image too
            rec.log(path, rr.Clear(recursive=False))
            self._frustum_image_shown &= path != WORLD_PINHOLE
        self._live = logged

    def _log_calibrated(self, log: Any, camera: Camera, result: Any,
                        image_size: tuple[int, int], encoded: Any) -> None:
        refs = dict(getattr(result, "reference_points", {}) or {})
        self._log_image_overlays(log, camera, result, refs, image_size)
        self._log_construction(log, camera, refs, image_size)
        self._log_camera(log, camera, image_size, encoded)
        self._log_plots(log, camera, result)

    def _log_image_overlays(self, log: Any, camera: Camera, result: Any,
                            refs: dict[str, tuple[float, float]],
                            image_size: tuple[int, int]) -> None:
        """The points found, and the court and its objects drawn back with the camera."""
        ui = rr.components.Radius.ui_points
        keypoints = dict(getattr(result, "keypoints", {}) or {})
        if keypoints or refs:
            names = list(keypoints) + list(refs)
            uv = np.array([keypoints[n] for n in keypoints] + [refs[n] for n in refs],
                          float).reshape(-1, 2)
            colours = [KEYPOINT_RGB] * len(keypoints) + [REFERENCE_RGB] * len(refs)
            log(IMAGE_KEYPOINTS, rr.Points2D(uv, labels=names, colors=colours, radii=ui(4.0)))
        strips = project_polylines(camera, self._court_polys, image_size)
        obj = project_polylines(camera, self._object_polys, image_size)
        if strips or obj:
            log(IMAGE_COURT, rr.LineStrips2D(
                strips + obj, radii=ui(1.0),
                colors=[PROJECTED_COURT_RGB] * len(strips) + [PROJECTED_OBJECT_RGB] * len(obj)))

    def _log_construction(self, log: Any, camera: Camera,
                          refs: dict[str, tuple[float, float]],
                          image_size: tuple[int, int]) -> None:
        """The bird's-eye view: Chen's construction and the image's footprint. Pe, E' and L3
        come from the measured off-plane point, else from the court's one the camera sees
        nearest the image centre, through the camera (labelled predicted, in
        :data:`PREDICTED_RGB`)."""
        court = self.court
        ui = rr.components.Radius.ui_points
        reference = next(((court.keypoints[n], e) for n, e in refs.items()
                          if n in court.keypoints), None)
        predicted = reference is None
        if predicted:
            guess = predicted_reference(camera, court.off_plane_points, image_size)
            reference = None if guess is None else guess[1:]
        geo = chen_geometry(camera, reference)
        mark = " (predicted)" if predicted else ""
        for path, key, colour, label in ((G_PRIME, "G_prime", G_PRIME_RGB, "G'"),
                                         (P0, "P0", P0_RGB, "P0"), (P1, "P1", P1_RGB, "P1"),
                                         (PE, "Pe", PE_RGB, "Pe"),
                                         (E_PRIME, "E_prime", E_PRIME_RGB, "E'")):
            p = geo.get(key)
            if p is not None and np.isfinite(p).all():
                if key in ("Pe", "E_prime"):
                    colour, label = (PREDICTED_RGB if predicted else colour), label + mark
                log(path, rr.Points2D([p], labels=[label], colors=colour,
                                      radii=self._point_radius))
        seg = segment_through([geo["G_prime"], geo["P1"], geo["P0"]])
        if seg is not None:
            log(L2, rr.LineStrips2D([seg], labels=["L2"], colors=L2_RGB, radii=ui(1.5)))
        if reference is not None:
            seg = segment_through([geo["Pe"], geo["E_prime"], geo["G_prime"]])
            if seg is not None:
                log(L3, rr.LineStrips2D([seg], labels=["L3" + mark], radii=ui(1.5),
                                        colors=PREDICTED_RGB if predicted else L3_RGB))
        depth = self.footprint_depth_m or (float(np.linalg.norm(camera.centre[:2]))
                                           + 2.0 * court.length)
        fp = ground_footprint(camera, image_size, depth)
        if fp is not None:
            log(FOOTPRINT, rr.LineStrips2D([fp], colors=FOOTPRINT_RGB, radii=ui(1.5)))

    def _log_camera(self, log: Any, camera: Camera, image_size: tuple[int, int],
                    encoded: Any) -> None:
        """The 3-D camera: its pose and its pinhole (with the frame in the frustum)."""
        # Our R maps world to camera (x_cam = R (X - C)); rerun's Transform3D on the camera
        # entity is given parent-from-child, i.e. camera -> world: X = R^T x_cam + C, so
        # translation C and mat3x3 R^T.  The Pinhole's camera axes are OpenCV's (RDF).
        log(WORLD_CAMERA, rr.Transform3D(translation=camera.centre, mat3x3=camera.R.T,
                                         relation=rr.TransformRelation.ParentFromChild))
        w, h = image_size
        cx, cy = camera.principal_point
        plane = max(1.0, 0.1 * float(np.linalg.norm(camera.centre)))
        pinhole = rr.Pinhole(focal_length=camera.focal_px, principal_point=(cx, cy), width=w,
                             height=h, camera_xyz=rr.ViewCoordinates.RDF,
                             image_plane_distance=plane)
        if self.frustum_image and encoded is not None:
            log(WORLD_PINHOLE, pinhole, encoded)
        else:
            if self._frustum_image_shown:  # drop an earlier frame's image from the frustum
                self.rec.log(WORLD_PINHOLE, rr.Clear(recursive=False))
            log(WORLD_PINHOLE, pinhole)
        self._frustum_image_shown = self.frustum_image and encoded is not None

    def _log_plots(self, log: Any, camera: Camera, result: Any) -> None:
        """The scalars over time, one plot per quantity (:data:`PLOT_PANELS`): focal, angles,
        position, reprojection error and confidence, each with its error band where the result
        has a standard deviation for it (``FrameResult.std``)."""
        pan, tilt, roll = camera.angles_deg
        rms = getattr(result, "reproj_rms_px", None)
        x, y, z = (float(v) for v in camera.centre)
        values = {"focal_px": camera.focal_px, "pan_deg": pan, "tilt_deg": tilt,
                  "roll_deg": roll, "cam_x": x, "cam_y": y, "cam_z": z, "reproj_rms_px": rms,
                  "confidence": getattr(result, "confidence", None)}
        std = getattr(result, "std", None) or {}
        for name in PLOT_NAMES:
            v = values[name]
            if v is None or not math.isfinite(v):
                continue
            log(f"{PLOTS}/{name}", rr.Scalars(float(v)))
            sd = std.get(name)
            if sd is not None and math.isfinite(sd):
                for side, sign in zip(BAND, (-1.0, 1.0)):
                    log(f"{PLOTS}/{name}/{side}", rr.Scalars(float(v) + sign * float(sd)))
