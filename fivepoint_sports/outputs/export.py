"""A camera CSV's cameras in other tools' formats (``fivepoint export``), and readers that load
them back as :class:`~fivepoint_sports.camera.Camera` (for round trips and for checking a file).

Each ``ok`` row of the CSV is one camera; rows with any other status (``uncertain`` too) and a
last row cut short by a killed run are skipped, and counted by status. A frame is named
``<source stem>_<frame:06d>``. The image size is the row's ``width``, ``height`` where it has
them, else ``round(2 cx)``, ``round(2 cy)`` (the principal point defaults to the image centre).

``opencv``: one ``cv2.FileStorage`` YAML per frame, ``<name>.yml``, with ``source``, ``frame``,
``image_width``, ``image_height``, ``camera_matrix`` (K, 3 x 3), ``distortion_coefficients``
(``[k1, k2, 0, 0]``, 4 x 1), ``rvec`` and ``tvec`` (3 x 1, ``x_cam = Rodrigues(rvec) X + tvec``),
in our court frame (CONVENTIONS.md: metres, origin at the centre, Z up) and our pixels (OpenCV's:
integer coordinates are pixel centres): ``cv2.projectPoints(X, rvec, tvec, K, dist)`` gives
:meth:`Camera.project`'s pixels.

``colmap``: a COLMAP text model (``cameras.txt``, ``images.txt``, ``points3D.txt``, with the
headers of COLMAP's documented format): one ``RADIAL`` camera per frame (``f, cx, cy, k1, k2``;
COLMAP's RADIAL is OpenCV's first two radial terms on normalised coordinates), and one image per
frame with the world-to-camera pose (Hamilton quaternion ``QW QX QY QZ`` of R, ``T`` = tvec) in
our court frame. Two caveats: COLMAP puts the centre of the top-left pixel at (0.5, 0.5), ours is
at (0, 0), so the principal point is written **half a pixel larger** (``cx + 0.5``, ``cy + 0.5``;
the reader takes it off); and COLMAP's text format splits names at spaces, so a name's
whitespace is written as ``_``. NAME is a still's file name, or ``<stem>_<frame:06d>`` for a
frame of a video. No 3-D points: ``points3D.txt`` is its header alone.

``soccernet``: one JSON per frame, ``<name>.json``, with the keys of sn-calibration's
``Camera.to_json_parameters``. SoccerNet's pitch frame is not ours: origin at the centre mark,
x along the touchlines, y across, **z down** (its goal-post tops are at z = -2.44 m), right-handed,
and (read from its pitch model: the left goal at x < 0, the "bottom" touchline at y = +34) the
main camera on the y > 0 side. We write ``X_sn = (x, -y, -z)``, a half turn about X (a proper
rotation: the left goal stays at x < 0, our near touchline y < 0 becomes its y > 0 side), so
``position_meters`` is ``(cam_x, -cam_y, -cam_z)``. Its angles are reproduced exactly: SoccerNet's
world-to-camera rotation is ``(Rz(pan) Rx(tilt) Rz(roll))^T`` (z-x-z Euler angles of the camera's
axes in its pitch frame), decomposed as sn-calibration does (of the two solutions, the one with
the smaller |roll|). For a camera with |roll| < 90 deg that is ``pan_sn = 90 - pan`` (wrapped),
``tilt_sn = tilt``, ``roll_sn = -roll`` of our angles. ``x_focal_length = y_focal_length = f``,
``principal_point = [cx, cy]`` in our pixels (SoccerNet defines no sub-pixel origin; its reader
takes the image as ``2 cx`` by ``2 cy``), ``radial_distortion = [k1, k2, 0, 0, 0, 0]``
(its rational model's numerator, the same polynomial), no tangential or thin-prism terms. Only
the frame is changed, not the court: SoccerNet's pitch model is 105 x 68 m (corners at x = +-52.5,
y = +-34), ours has the court's own size with keypoints on the lines' centre-lines.
"""

from __future__ import annotations

import json
import re
from collections import Counter
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..camera import Camera
from .camera_csv import camera_from_row, read_camera_csv

#: the formats ``fivepoint export`` writes
FORMATS = ("opencv", "colmap", "soccernet")

#: the file suffixes the batch reader reads as still images (``batch.sources.IMAGE_SUFFIXES``,
#: a room above this one): a COLMAP image of such a source is named by its file name
STILL_SUFFIXES = frozenset({".jpg", ".jpeg", ".png", ".bmp", ".tif", ".tiff", ".webp"})

#: our court frame to SoccerNet's pitch frame: x kept, y and z reversed (its own inverse)
SOCCERNET_FROM_COURT = np.diag([1.0, -1.0, -1.0])

#: COLMAP's pixel coordinates minus ours (its top-left pixel's centre is at (0.5, 0.5))
COLMAP_PIXEL_OFFSET = 0.5

#: COLMAP models the reader takes: name -> number of parameters (f, cx, cy[, k1[, k2]])
COLMAP_MODELS = {"SIMPLE_PINHOLE": 3, "SIMPLE_RADIAL": 4, "RADIAL": 5}

COLMAP_CAMERAS_HEADER = ("# Camera list with one line of data per camera:\n"
                         "#   CAMERA_ID, MODEL, WIDTH, HEIGHT, PARAMS[]\n")
COLMAP_IMAGES_HEADER = ("# Image list with two lines of data per image:\n"
                        "#   IMAGE_ID, QW, QX, QY, QZ, TX, TY, TZ, CAMERA_ID, NAME\n"
                        "#   POINTS2D[] as (X, Y, POINT3D_ID)\n")
COLMAP_POINTS_HEADER = ("# 3D point list with one line of data per point:\n"
                        "#   POINT3D_ID, X, Y, Z, R, G, B, ERROR, TRACK[] as "
                        "(IMAGE_ID, POINT2D_IDX)\n"
                        "# Number of points: 0, mean track length: 0\n")


@dataclass(frozen=True, eq=False)
class ExportFrame:
    """One ``ok`` row of a camera CSV, ready to export."""

    source: str
    frame: int
    camera: Camera
    width: int
    height: int

    @property
    def name(self) -> str:
        """``<source stem>_<frame:06d>``: the frame's file name, less its suffix."""
        return f"{Path(self.source).stem}_{self.frame:06d}"

    @property
    def colmap_name(self) -> str:
        """COLMAP's NAME: a still's file name, a video frame's :attr:`name`; whitespace as
        ``_`` (COLMAP's text format splits at spaces)."""
        path = Path(self.source)
        name = path.name if path.suffix.lower() in STILL_SUFFIXES else self.name
        return re.sub(r"\s", "_", name)


@dataclass
class ExportResult:
    """What an export wrote: the files, the cameras, and the rows skipped by status."""

    paths: list[Path]
    exported: int
    skipped: Counter[str] = field(default_factory=Counter)


def export_frames(rows: Sequence[Mapping[str, str | None]], where: str = "camera CSV"
                  ) -> tuple[list[ExportFrame], Counter[str]]:
    """The frames of a camera CSV's ``ok`` rows, and the other rows counted by status (a last
    row cut short by a killed run as ``cut_short``); a ValueError naming ``where`` and the line
    of an ``ok`` row whose numbers are not a camera's."""
    frames: list[ExportFrame] = []
    skipped: Counter[str] = Counter()
    for line, row in enumerate(rows, start=2):
        if None in row or None in row.values():
            skipped["cut_short"] += 1
            continue
        try:
            camera = camera_from_row(row)  # type: ignore[arg-type]
            if camera is None:
                skipped[row.get("status") or "no_status"] += 1
                continue
            width, height = _image_size(row, camera)
            frames.append(ExportFrame(str(row["source"]), int(str(row["frame"])), camera,
                                      width, height))
        except (ValueError, TypeError) as exc:
            raise ValueError(f"{where}: line {line}: an ok row without a camera ({exc})"
                             ) from None
    return frames, skipped


def _image_size(row: Mapping[str, str | None], camera: Camera) -> tuple[int, int]:
    """The row's ``width``, ``height`` where it has them, else twice the principal point."""
    width, height = row.get("width"), row.get("height")
    if width and height:
        size = int(width), int(height)
    else:
        size = tuple(int(round(2.0 * c)) for c in camera.principal_point)
    if min(size) <= 0:
        raise ValueError(f"image size {size[0]} x {size[1]}")
    return size[0], size[1]


def check_unique_names(frames: Sequence[ExportFrame], fmt: str) -> None:
    """A ValueError where two frames would be written under one name (inputs of the same file
    name in different folders): the second would overwrite the first."""
    seen: dict[str, ExportFrame] = {}
    for f in frames:
        name = f.colmap_name if fmt == "colmap" else f.name
        if name in seen:
            a = seen[name]
            raise ValueError(f"{a.source} frame {a.frame} and {f.source} frame {f.frame} would "
                             f"both be exported as {name!r}; export them from separate CSVs")
        seen[name] = f


def export_cameras(csv_path: str | Path, fmt: str, out_dir: str | Path) -> ExportResult:
    """Write the cameras of a camera CSV's ``ok`` rows to ``out_dir`` (created if needed) in
    ``fmt`` (:data:`FORMATS`); a ValueError for a file that is not a camera CSV, an unknown
    format or clashing names (before anything is written), an OSError where the folder cannot
    be created or a file cannot be written."""
    if fmt not in FORMATS:
        raise ValueError(f"unknown format {fmt!r}: use one of {', '.join(FORMATS)}")
    frames, skipped = export_frames(read_camera_csv(csv_path), str(csv_path))
    check_unique_names(frames, fmt)
    out = Path(out_dir)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise OSError(f"cannot create {str(out)!r} ({exc.strerror or exc})") from None
    writer = {"opencv": write_opencv, "colmap": write_colmap, "soccernet": write_soccernet}[fmt]
    return ExportResult(writer(frames, out), len(frames), skipped)


# -- OpenCV ------------------------------------------------------------------------------------
def write_opencv(frames: Sequence[ExportFrame], out_dir: Path) -> list[Path]:
    """One ``cv2.FileStorage`` YAML per frame, ``<name>.yml``."""
    import cv2  # here: the command line starts without OpenCV

    paths = []
    for f in frames:
        path = out_dir / f"{f.name}.yml"
        K, dist, rvec, tvec = f.camera.to_opencv()
        try:
            fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_WRITE)
        except cv2.error:
            fs = None
        if fs is None or not fs.isOpened():
            raise OSError(f"cannot write {str(path)!r}")
        try:
            fs.write("source", f.source)
            fs.write("frame", f.frame)
            fs.write("image_width", f.width)
            fs.write("image_height", f.height)
            fs.write("camera_matrix", K)
            fs.write("distortion_coefficients", dist.reshape(4, 1))
            fs.write("rvec", rvec.reshape(3, 1))
            fs.write("tvec", tvec.reshape(3, 1))
        finally:
            fs.release()
        paths.append(path)
    return paths


def read_opencv(path: Path) -> Camera:
    """The camera of one YAML :func:`write_opencv` wrote (a pinhole with ``k1``, ``k2``)."""
    import cv2  # here: the command line starts without OpenCV

    fs = cv2.FileStorage(str(path), cv2.FILE_STORAGE_READ)
    if not fs.isOpened():
        raise ValueError(f"{path}: not an OpenCV FileStorage file")
    try:
        K, dist, rvec, tvec = (fs.getNode(key).mat() for key in (
            "camera_matrix", "distortion_coefficients", "rvec", "tvec"))
    finally:
        fs.release()
    if any(m is None for m in (K, dist, rvec, tvec)):
        raise ValueError(f"{path}: needs camera_matrix, distortion_coefficients, rvec, tvec")
    dist = np.concatenate([dist.ravel(), np.zeros(4)])
    if K[0, 0] != K[1, 1] or K[0, 1] != 0.0 or np.any(dist[2:] != 0.0):
        raise ValueError(f"{path}: only square pixels, no skew and k1, k2 are read")
    camera = Camera.from_opencv(rvec, tvec, float(K[0, 0]), K[:2, 2])
    return camera.with_lens(float(dist[0]), float(dist[1]))


# -- COLMAP ------------------------------------------------------------------------------------
def colmap_rotation(wxyz: tuple[float, float, float, float]) -> np.ndarray:
    """The rotation (3, 3) of a Hamilton quaternion ``(w, x, y, z)`` (normalised first)."""
    w, x, y, z = np.asarray(wxyz, float) / np.linalg.norm(wxyz)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def colmap_quaternions(R: np.ndarray) -> np.ndarray:
    """(N, 4) Hamilton quaternions ``(w, x, y, z)``, ``w >= 0``, of (N, 3, 3) rotations."""
    from scipy.spatial.transform import Rotation  # here: SciPy's spatial takes 0.2-0.4 s

    xyzw = Rotation.from_matrix(np.asarray(R, dtype=float).reshape(-1, 3, 3)).as_quat()
    wxyz = np.roll(xyzw, 1, axis=1)
    return wxyz * np.where(wxyz[:, :1] < 0, -1.0, 1.0)


def _numbers(values: Sequence[float]) -> str:
    """Numbers as COLMAP text, each to the last bit (``repr`` of a Python float)."""
    return " ".join(repr(float(v)) for v in values)


def write_colmap(frames: Sequence[ExportFrame], out_dir: Path) -> list[Path]:
    """A COLMAP text model: one RADIAL camera and one image per frame, no 3-D points."""
    n = len(frames)
    quats = colmap_quaternions(np.array([f.camera.R for f in frames])) if n else np.zeros((0, 4))
    cameras, images = [], []
    for k, (f, q) in enumerate(zip(frames, quats), start=1):
        cam = f.camera
        cx, cy = cam.principal_point + COLMAP_PIXEL_OFFSET
        cameras.append(f"{k} RADIAL {f.width} {f.height} "
                       f"{_numbers((cam.focal_px, cx, cy, cam.k1, cam.k2))}\n")
        images.append(f"{k} {_numbers((*q, *cam.tvec))} {k} {f.colmap_name}\n\n")
    texts = {"cameras.txt": COLMAP_CAMERAS_HEADER + f"# Number of cameras: {n}\n"
             + "".join(cameras),
             "images.txt": COLMAP_IMAGES_HEADER
             + f"# Number of images: {n}, mean observations per image: 0\n" + "".join(images),
             "points3D.txt": COLMAP_POINTS_HEADER}
    paths = []
    for name, text in texts.items():
        paths.append(out_dir / name)
        paths[-1].write_text(text, encoding="utf-8")
    return paths


def _data_lines(path: Path) -> list[str]:
    """The lines of a COLMAP text file that are not comments."""
    return [line for line in path.read_text(encoding="utf-8").splitlines()
            if not line.startswith("#")]


def read_colmap(model_dir: Path) -> list[tuple[str, Camera]]:
    """(NAME, camera) of each image of a COLMAP text model (RADIAL, SIMPLE_RADIAL or
    SIMPLE_PINHOLE cameras), in ``images.txt``'s order; principal points in our pixels."""
    intrinsics: dict[str, list[float]] = {}
    out = []
    try:
        for line in _data_lines(model_dir / "cameras.txt"):
            if not line.strip():
                continue
            cam_id, model, _w, _h, *params = line.split()
            if COLMAP_MODELS.get(model) != len(params):
                raise ValueError(f"camera {cam_id}: model {model} with {len(params)} "
                                 f"parameters is not read (only {', '.join(COLMAP_MODELS)})")
            intrinsics[cam_id] = [float(p) for p in params] + [0.0] * (5 - len(params))
        for line in _data_lines(model_dir / "images.txt")[0::2]:  # then its points' line
            _id, *pose, cam_id, name = line.split(maxsplit=9)
            qw, qx, qy, qz, *t = (float(v) for v in pose)
            R = colmap_rotation((qw, qx, qy, qz))
            f, cx, cy, k1, k2 = intrinsics[cam_id]
            pp = np.array([cx, cy]) - COLMAP_PIXEL_OFFSET
            out.append((name, Camera(f, R, -R.T @ np.array(t), pp, k1=k1, k2=k2)))
    except (ValueError, KeyError) as exc:
        raise ValueError(f"{model_dir}: not a COLMAP text model we read ({exc})") from None
    return out


# -- SoccerNet ---------------------------------------------------------------------------------
def _rz(a: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotations about z by ``a`` (N,) rad."""
    c, s, o, i = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
    return np.stack([c, -s, o, s, c, o, o, o, i], axis=-1).reshape(-1, 3, 3)


def _rx(a: np.ndarray) -> np.ndarray:
    """(N, 3, 3) rotations about x by ``a`` (N,) rad."""
    c, s, o, i = np.cos(a), np.sin(a), np.zeros_like(a), np.ones_like(a)
    return np.stack([i, o, o, o, c, -s, o, s, c], axis=-1).reshape(-1, 3, 3)


def soccernet_rotation(angles_deg: np.ndarray) -> np.ndarray:
    """(N, 3, 3) world-to-camera rotations in SoccerNet's pitch frame from (N, 3) pan, tilt,
    roll (deg): ``(Rz(pan) Rx(tilt) Rz(roll))^T``, as sn-calibration's camera reads them."""
    p, t, r = np.radians(np.asarray(angles_deg, dtype=float).reshape(-1, 3)).T
    return np.transpose(_rz(p) @ _rx(t) @ _rz(r), (0, 2, 1))


def _zxz_solution(O: np.ndarray, t: np.ndarray) -> np.ndarray:
    """(N, 3) pan, tilt, roll (rad) with ``O = Rz(pan) Rx(tilt) Rz(roll)`` for the tilts ``t``
    (N,) whose cosine is ``O[2, 2]``."""
    s = np.where(np.sin(t) > 0, 1.0, -1.0)
    pan = np.arctan2(s * O[:, 0, 2], -s * O[:, 1, 2])
    roll = np.arctan2(s * O[:, 2, 0], s * O[:, 2, 1])
    return np.column_stack([pan, t, roll])


def soccernet_angles(R: np.ndarray) -> np.ndarray:
    """(N, 3) pan, tilt, roll (deg) of (N, 3, 3) world-to-camera rotations in SoccerNet's frame,
    as sn-calibration decomposes them: of the two z-x-z solutions (tilt and -tilt) the one with
    the smaller |roll|. Looking straight along its z axis (tilt 0 or 180), where pan and roll
    are one angle, it is given as pan (roll 0)."""
    O = np.transpose(np.asarray(R, dtype=float).reshape(-1, 3, 3), (0, 2, 1))  # camera axes
    t = np.arccos(np.clip(O[:, 2, 2], -1.0, 1.0))
    first, second = _zxz_solution(O, t), _zxz_solution(O, -t)
    best = np.where((np.abs(first[:, 2]) < np.abs(second[:, 2]))[:, None], first, second)
    along_z = np.hypot(O[:, 0, 2], O[:, 1, 2]) < 1e-12
    best[along_z] = np.column_stack([np.arctan2(O[along_z, 1, 0], O[along_z, 0, 0]),
                                     t[along_z], np.zeros(int(along_z.sum()))])
    return np.degrees(best)


def soccernet_parameters(cameras: Sequence[Camera]) -> list[dict]:
    """sn-calibration's ``Camera.to_json_parameters`` dictionary of each camera."""
    if not cameras:
        return []
    F = SOCCERNET_FROM_COURT
    R = np.array([c.R for c in cameras]) @ F  # x_cam = R (X - C) = (R F) (F X - F C)
    angles = soccernet_angles(R)
    return [{"pan_degrees": float(a[0]), "tilt_degrees": float(a[1]),
             "roll_degrees": float(a[2]), "position_meters": (F @ c.centre).tolist(),
             "x_focal_length": c.focal_px, "y_focal_length": c.focal_px,
             "principal_point": c.principal_point.tolist(),
             "radial_distortion": [c.k1, c.k2, 0.0, 0.0, 0.0, 0.0],
             "tangential_distortion": [0.0, 0.0], "thin_prism_distortion": [0.0] * 4}
            for c, a in zip(cameras, angles)]


def write_soccernet(frames: Sequence[ExportFrame], out_dir: Path) -> list[Path]:
    """One SoccerNet camera JSON per frame, ``<name>.json``."""
    paths = []
    for f, params in zip(frames, soccernet_parameters([f.camera for f in frames])):
        path = out_dir / f"{f.name}.json"
        path.write_text(json.dumps(params, indent=4) + "\n", encoding="utf-8")
        paths.append(path)
    return paths


def read_soccernet(path: Path) -> Camera:
    """The camera (our court frame) of a SoccerNet camera JSON with square pixels and only the
    first two radial terms (what :func:`write_soccernet` writes)."""
    try:
        d = json.loads(path.read_text(encoding="utf-8"))
        angles = [float(d[k]) for k in ("pan_degrees", "tilt_degrees", "roll_degrees")]
        position = np.array(d["position_meters"], dtype=float)
        fx, fy = float(d["x_focal_length"]), float(d["y_focal_length"])
        pp = np.array(d["principal_point"], dtype=float)
        radial = np.array(d.get("radial_distortion", [0.0] * 6), dtype=float)
        others = np.array([*d.get("tangential_distortion", []),
                           *d.get("thin_prism_distortion", [])], dtype=float)
    except (ValueError, KeyError, TypeError) as exc:
        raise ValueError(f"{path}: not a SoccerNet camera JSON ({exc})") from None
    if fx != fy or radial.shape != (6,) or np.any(radial[2:] != 0) or np.any(others != 0):
        raise ValueError(f"{path}: only square pixels and the radial terms k1, k2 are read")
    F = SOCCERNET_FROM_COURT
    R = soccernet_rotation(np.array(angles))[0] @ F
    return Camera(fx, R, F @ position, pp, k1=float(radial[0]), k2=float(radial[1]))


# -- reading back ------------------------------------------------------------------------------
def read_export(path: str | Path, fmt: str) -> list[tuple[str, Camera]]:
    """(name, camera) of each camera an export wrote: ``path`` is the folder (or, for opencv
    and soccernet, one file). Names are the files' stems (COLMAP: the images' NAMEs)."""
    path = Path(path)
    if fmt == "colmap":
        return read_colmap(path)
    suffix, reader = {"opencv": (".yml", read_opencv),
                      "soccernet": (".json", read_soccernet)}.get(fmt, ("", None))
    if reader is None:
        raise ValueError(f"unknown format {fmt!r}: use one of {', '.join(FORMATS)}")
    files = sorted(path.glob(f"*{suffix}")) if path.is_dir() else [path]
    return [(p.stem, reader(p)) for p in files]

