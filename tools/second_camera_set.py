#!/usr/bin/python3
"""Second, independent evaluation-data generator for MarkerLabel.

Renders camera-like frames of ArUco markers (DICT_ARUCO_ORIGINAL) printed on plates in a
hall-like scene and writes OUTDIR/frames/F_NNNN.jpg plus OUTDIR/ground_truth.json.

    /usr/bin/python3 tools/second_camera_set.py OUTDIR --seed N [--frames 100] [--backgrounds DIR]

The scene is composed in linear light (area coverage, lighting, shadows and blur behave like
optics there), then gamma-encoded, noised and JPEG-compressed like a webcam. Ground-truth
corners are the outer edges of the black border, in image coordinates with pixel centres at
integers; OpenCV's unrefined corners (centres of the outermost dark pixels) lie ~0.5 px inside.
"""
import argparse
import json
import math
import os

import cv2
import numpy as np

W, H = 1280, 720
FOCAL = 920.0                                  # ~ Logitech C920 at 1280x720
PP = ((W - 1) / 2.0, (H - 1) / 2.0)
GAMMA = 2.2
UNIT = [(0, 0), (1, 0), (1, 1), (0, 1)]        # marker outer border, ArUco corner order
# The RCLL set of ../shared/CONTEXT.md (rulebook table: team 1/2, machine digit, side 1/2).
RCLL = [101, 102, 103, 104, 111, 112, 113, 114, 121, 122, 131, 132, 141, 142,
        201, 202, 203, 204, 211, 212, 213, 214, 221, 222, 231, 232, 241, 242]
RCLL_SET = set(RCLL)
FOREIGN = np.setdiff1d(np.arange(1024), RCLL)  # every other ID of the dictionary
# Backgrounds showing boards, markers, text, logos, paintings, renderings or maps are skipped.
SKIP = ('board', 'chess', 'aruco', 'text', 'calib', 'left', 'right', 'pic', 'logo', 'box',
        'cards', 'blob', 'digits', 'ellipses', 'gradient', 'mask', 'notes', 'sudoku', 'templ',
        'tmpl', 'pca', 'ml.', 'fish', 'graf', 'license', 'messi', 'starry', 'blender', 'blox',
        'aloegt')

AR = cv2.aruco
DICT = AR.getPredefinedDictionary(AR.DICT_ARUCO_ORIGINAL)


def detect(grey):
    """Plain OpenCV detector with default parameters (4.6 and 4.7+ APIs)."""
    if hasattr(AR, 'ArucoDetector'):
        return AR.ArucoDetector(DICT, AR.DetectorParameters()).detectMarkers(grey)[1]
    return AR.detectMarkers(grey, DICT, parameters=AR.DetectorParameters_create())[1]


def to_lin(v):
    return (np.asarray(v, np.float32) / 255.0) ** GAMMA


def overlap(a, b):
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


# ---------------------------------------------------------------- printed patterns
def pattern(kind, p):
    """Ink coverage (p x p, 1 = ink) over the unit square of a marker or a distractor."""
    i, j = np.arange(p)[:, None], np.arange(p)[None, :]
    if kind[0] == 'marker':                  # 7x7 cells of the real code
        draw = AR.generateImageMarker if hasattr(AR, 'generateImageMarker') else AR.drawMarker
        kind = ('bits', (draw(DICT, int(kind[1]), 7) < 128).astype(np.float32))
    if kind[0] == 'bits':                    # 7x7 cells (distractors: a grid checked invalid)
        return np.kron(kind[1], np.ones((p // 7, p // 7), np.float32))
    if kind[0] == 'checker':                 # n x n checkerboard, no closed black ring
        return (((i * kind[1] // p) + (j * kind[1] // p)) % 2).astype(np.float32)
    if kind[0] == 'frame':                   # black square ring, empty or with a centre block
        t, out = int(p * kind[1]), np.ones((p, p), np.float32)
        out[t:p - t, t:p - t] = 0
        if kind[2]:
            out[p // 3:p - p // 3, p // 3:p - p // 3] = 1
        return out
    if kind[0] == 'bars':                    # label-like stripes
        return np.broadcast_to((i * kind[1] // p) % 2 == 0, (p, p)).astype(np.float32)
    return np.ones((p, p), np.float32)       # solid square


def distractor_kind(rng):
    """A square, marker-like pattern that OpenCV does not read as any dictionary marker."""
    while True:
        r, cells = rng.random(), np.ones((7, 7), np.float32)
        cells[1:6, 1:6] = rng.random((5, 5)) < 0.5
        kind = (('checker', int(rng.integers(3, 9))) if r < 0.3 else
                ('frame', float(rng.uniform(0.12, 0.3)), bool(rng.random() < 0.5)) if r < 0.5 else
                ('bits', cells) if r < 0.8 else ('bars', int(rng.integers(5, 12))) if r < 0.9 else ('solid',))
        img = np.full((112, 112), 255, np.uint8)
        img[21:91, 21:91] = (255 * (1 - pattern(kind, 70))).astype(np.uint8)
        ids = detect(img)
        if ids is None or len(ids) == 0:
            return kind


# ---------------------------------------------------------------- geometry
def rodrigues(v):
    return cv2.Rodrigues(np.asarray(v, np.float64).reshape(3, 1))[0]


def project(hm, pts, depth=False):
    q = np.column_stack([np.asarray(pts, np.float64), np.ones(len(pts))]) @ hm.T
    return q[:, 2] if depth else q[:, :2] / q[:, 2:3]


def rect(e):
    return [(e[0], e[1]), (e[2], e[1]), (e[2], e[3]), (e[0], e[3])]


def homography(it, centre, side):
    """Unit marker square -> image pixels. The marker first faces the viewing ray through
    `centre`, is then tilted about an in-plane axis and rolled, and put at the distance that
    makes sqrt(projected area) = side. Returns the homography and that distance."""
    d = np.array([(centre[0] - PP[0]) / FOCAL, (centre[1] - PP[1]) / FOCAL, 1.0])
    d /= np.linalg.norm(d)
    e2 = np.array([0.0, 1.0, 0.0]) - d * d[1]
    e2 /= np.linalg.norm(e2)
    e1 = np.cross(e2, d)                     # image-right, image-down for a frontal marker
    axis = math.cos(it['phi']) * e1 + math.sin(it['phi']) * e2
    rot = rodrigues(d * it['roll']) @ rodrigues(axis * it['tilt'])
    e1, e2 = rot @ e1, rot @ e2
    k = np.array([[FOCAL, 0, PP[0]], [0, FOCAL, PP[1]], [0, 0, 1]])
    dist = FOCAL / side
    for _ in range(4):
        hm = k @ np.column_stack([e1, e2, d * dist - 0.5 * e1 - 0.5 * e2])
        dist *= math.sqrt(abs(cv2.contourArea(project(hm, UNIT).astype(np.float32)))) / side
    return k @ np.column_stack([e1, e2, d * dist - 0.5 * e1 - 0.5 * e2]), dist


def visible_fraction(quad):
    img = np.float32([[-0.5, -0.5], [W - 0.5, -0.5], [W - 0.5, H - 0.5], [-0.5, H - 0.5]])
    q = quad.astype(np.float32)
    if cv2.contourArea(q, oriented=True) < 0:
        q = q[::-1].copy()
    area = cv2.contourArea(q)
    return cv2.intersectConvexConvex(q, img)[0] / area if area > 0 else 0.0


def bbox(quad, pad=0):
    x0, y0 = np.floor(quad.min(0)).astype(int) - pad
    x1, y1 = np.ceil(quad.max(0)).astype(int) + pad
    return max(x0, 0), max(y0, 0), min(x1, W - 1), min(y1, H - 1)


# ---------------------------------------------------------------- layers
def warp_layer(img, cov, ext, hm, col0, col1, k):
    """Paint texture `cov` (0 -> col0, 1 -> col1, linear colours) that covers the marker-plane
    rectangle ext through hm, k-times supersampled and area-averaged, so edges carry their true
    pixel coverage. tinv maps texel centres to the plane; A maps image pixel centres to
    supersampled pixel centres (image x -> k*x + (k-1)/2)."""
    th, tw = cov.shape
    rx, ry = tw / (ext[2] - ext[0]), th / (ext[3] - ext[1])
    tinv = np.array([[1 / rx, 0, 0.5 / rx + ext[0]], [0, 1 / ry, 0.5 / ry + ext[1]], [0, 0, 1]])
    x0, y0, x1, y1 = bbox(project(hm, rect(ext)), 2)
    if x1 <= x0 or y1 <= y0:
        return
    w, h = x1 - x0 + 1, y1 - y0 + 1
    a = np.array([[k, 0, (k - 1) / 2 - k * x0], [0, k, (k - 1) / 2 - k * y0], [0, 0, 1]])
    ss = cv2.warpPerspective(np.dstack([cov, np.ones_like(cov)]), a @ hm @ tinv, (k * w, k * h),
                             flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=0)
    lo = cv2.resize(ss, (w, h), interpolation=cv2.INTER_AREA)
    c, alpha = lo[..., 0:1], lo[..., 1:2]
    roi = img[y0:y1 + 1, x0:x1 + 1]
    roi[:] = roi * (1 - alpha) + col0 * (alpha - c) + col1 * c


def aa_mask(draw):
    """Anti-aliased full-frame mask (0..1) from a cv2 drawing call in 1/16 px units."""
    m = np.zeros((H, W), np.uint8)
    draw(m)
    return m.astype(np.float32) / 255.0


def fixed(pts):
    return np.round(np.asarray(pts) * 16).astype(np.int32)


def occluder_mask(oc, quad, side):
    """Blob centred near one marker corner, or a bar coming in over that corner."""
    c = quad[oc['corner']]
    out = c - quad.mean(0)
    out /= np.linalg.norm(out) + 1e-9
    if oc['kind'] == 'blob':
        p = fixed(c + out * oc['shift'] * side)
        ax = (int(oc['a'] * side * 16), int(oc['b'] * side * 16))
        return aa_mask(lambda m: cv2.ellipse(m, (int(p[0]), int(p[1])), ax, oc['angle'], 0, 360,
                                             255, -1, cv2.LINE_AA, 4))
    ang = math.atan2(out[1], out[0]) + math.radians(oc['angle']) * 0.3
    across = np.array([-math.sin(ang), math.cos(ang)]) * oc['a'] * side * 2
    base, far = c - out * oc['depth'] * side, c + out * oc['length'] * side
    poly = np.array([base + across, base - across, far - across, far + across])
    return aa_mask(lambda m: cv2.fillPoly(m, [fixed(poly)], 255, cv2.LINE_AA, 4))


def apply_shadow(shade, sh, quad, pq, side):
    """Hard, straight or slightly curved shadow edge through the marker and its plate; the
    shadowed side fades out only far away (the shadow of some object near the plate)."""
    x0, y0, x1, y1 = bbox(pq, int(side * sh['reach']))
    if x1 <= x0 or y1 <= y0:
        return
    ys, xs = np.mgrid[y0:y1 + 1, x0:x1 + 1].astype(np.float32)
    p = quad.mean(0) + np.array(sh['offset']) * side
    n = (math.cos(sh['angle']), math.sin(sh['angle']))
    dx, dy = xs - p[0], ys - p[1]
    sd = n[0] * dx + n[1] * dy + sh['curv'] / side * (n[0] * dy - n[1] * dx) ** 2
    edge = 1 / (1 + np.exp(-np.clip(sd / sh['soft'], -30, 30)))
    pc = pq.mean(0)
    fall = np.clip(1.5 - np.hypot(xs - pc[0], ys - pc[1]) / (side * sh['reach'] * 0.7), 0, 1)
    dark = (1 - sh['dark']) ** GAMMA          # darkening given on encoded grey values
    shade[y0:y1 + 1, x0:x1 + 1] *= 1 - (1 - dark) * edge * fall


# ---------------------------------------------------------------- camera
def motion_kernel(length, angle_deg):
    """Straight streak of exact sub-pixel length, centred (exposure midpoint = ground truth):
    points along the segment splatted bilinearly."""
    n = int(math.ceil(length)) + 3 | 1
    t = np.linspace(-length / 2, length / 2, max(2, int(length * 8)))
    a = math.radians(angle_deg)
    x, y = (n - 1) / 2 + t * math.cos(a), (n - 1) / 2 + t * math.sin(a)
    ix, iy = np.floor(x).astype(int), np.floor(y).astype(int)
    fx, fy = x - ix, y - iy
    k = np.zeros((n + 1, n + 1))
    np.add.at(k, (np.r_[iy, iy, iy + 1, iy + 1], np.r_[ix, ix + 1, ix, ix + 1]),
              np.r_[(1 - fx) * (1 - fy), fx * (1 - fy), (1 - fx) * fy, fx * fy])
    return (k[:n, :n] / k.sum()).astype(np.float32)


def disc_kernel(r):
    """Defocus disc (pillbox) with anti-aliased rim."""
    n, s = 2 * int(math.ceil(r)) + 3, 8
    g = (np.arange(n * s) + 0.5) / s - n / 2
    inside = (g[None, :] ** 2 + g[:, None] ** 2 <= r * r).astype(np.float32)
    k = inside.reshape(n, s, n, s).mean(axis=(1, 3))
    return k / k.sum()


def camera(img, fr, rng):
    """Lens softness and motion/defocus blur on the whole scene in linear light, then gamma
    encoding, optional grey sensor, signal-dependent noise and hot/dead pixels."""
    img = cv2.GaussianBlur(img, (0, 0), fr['lens'])
    k = motion_kernel(fr['motion_length'], fr['motion_angle']) if fr['motion_length'] > 0 else \
        disc_kernel(fr['defocus_radius']) if fr['defocus_radius'] > 0 else None
    img = img if k is None else cv2.filter2D(img, -1, k, borderType=cv2.BORDER_REFLECT)
    enc = np.clip(img, 0, 1) ** (1 / GAMMA) * 255
    if fr['grey']:
        enc = cv2.cvtColor(enc, cv2.COLOR_BGR2GRAY)
    sigma = np.sqrt(fr['noise0'] ** 2 + fr['noise_gain'] * enc)
    enc = enc + rng.standard_normal(enc.shape).astype(np.float32) * sigma
    for dens, lo, hi in ((fr['salt'], 190, 255), (fr['salt'] * 0.4, 0, 60)):
        hit = rng.random(enc.shape[:2]) < dens
        v = rng.uniform(lo, hi, int(hit.sum())).astype(np.float32)
        enc[hit] = v[:, None] if enc.ndim == 3 else v
    return np.clip(enc + 0.5, 0, 255).astype(np.uint8)


# ---------------------------------------------------------------- scene content
class Backgrounds:
    def __init__(self, folder):
        names = sorted(f for f in os.listdir(folder) if f.lower().endswith(('.jpg', '.jpeg', '.png'))
                       and not any(s in f.lower() for s in SKIP))
        self.paths = [os.path.join(folder, f) for f in names]
        if not self.paths:
            raise SystemExit('no usable background photos in ' + folder)
        self.cache = {}

    def get(self, rng, w=W, h=H, wide=False):
        """Random crop of a photo, dimmed and partly desaturated towards a hall's look."""
        p = self.paths[int(rng.integers(len(self.paths)))]
        if p not in self.cache:
            self.cache[p] = cv2.imread(p, cv2.IMREAD_COLOR)
        src = self.cache[p]
        sh, sw = src.shape[:2]
        ch = min(sh, sw * h / w) * rng.uniform(0.85 if wide else 0.7, 1.0)   # little upscaling
        cw = ch * w / h
        x, y = rng.uniform(0, sw - cw), rng.uniform(0, sh - ch)
        crop = src[int(y):int(y + ch), int(x):int(x + cw)]
        if rng.random() < 0.5:
            crop = crop[:, ::-1]
        out = cv2.resize(crop, (w, h), interpolation=cv2.INTER_AREA if cw > w else cv2.INTER_CUBIC)
        out = out.astype(np.float32)
        grey = out.mean(2, keepdims=True)
        out = grey + (out - grey) * rng.uniform(0.4, 1.0)
        return to_lin(np.clip(out * rng.uniform(0.55, 1.05), 0, 255))


def sample_side(rng):
    """sqrt(area) in px: half small (20-40), a few tiny (18-20), the rest log-uniform to 220."""
    u = rng.random()
    return rng.uniform(20, 40) if u < 0.5 else rng.uniform(18, 20) if u < 0.55 else \
        math.exp(rng.uniform(math.log(40), math.log(220)))


def some_id(rng, p_rcll, used):
    """An RCLL ID with probability p_rcll, else a foreign one; never twice in a frame (each
    RCLL marker exists once on the field)."""
    i = int(rng.choice([x for x in (RCLL if rng.random() < p_rcll else FOREIGN) if x not in used]))
    used.add(i)
    return i


def make_item(rng, kind, side):
    """One plate (marker or distractor) with its print, pose and effects; position comes later."""
    low = rng.random() < 0.25                                   # low-contrast print
    tint = rng.uniform(-4, 4, 3)
    plate = rng.uniform(150, 200) if low else rng.uniform(200, 250)
    ink = rng.uniform(40, 90) if low else rng.uniform(8, 35)
    margins = np.clip(rng.uniform(0.1, 0.4) * rng.uniform(0.8, 1.25, 4), 0.1, 0.4)   # l, t, r, b
    p = 7 * int(np.clip(math.ceil(4 * side * 1.3 / 7), 6, 140))  # texels >= supersampled pixels
    ml, mt, mr, mb = np.round(margins * p).astype(int)
    tex = np.zeros((p + mt + mb, p + ml + mr), np.float32)
    tex[mt:mt + p, ml:ml + p] = pattern(kind, p)
    roll = rng.normal(0, 0.17) if rng.random() < 0.7 else rng.uniform(-math.pi, math.pi)
    it = dict(kind=kind, side=side, tex=tex, ext=(-ml / p, -mt / p, 1 + mr / p, 1 + mb / p),
              plate=to_lin(np.clip(plate + tint, 0, 255)), ink=to_lin(np.clip(ink + tint / 2, 0, 255)),
              tilt=math.radians(rng.uniform(0, 60)), phi=rng.uniform(0, 2 * math.pi), roll=roll,
              cut=False, face=None, shadow=None, occ=None, low=low, margin=float(margins.min()))
    if rng.random() < 0.5:                   # machine face the plate is mounted on
        it['face'] = dict(grow=rng.uniform(0.4, 1.5, 4), body=to_lin(rng.uniform(25, 140, 1).repeat(3)),
                          band=to_lin(rng.uniform(110, 200, 1).repeat(3)), band_pos=rng.uniform(0.2, 0.8))
    if rng.random() < 0.25:
        it['shadow'] = dict(offset=rng.uniform(-0.3, 0.3, 2), angle=rng.uniform(0, 2 * math.pi),
                            curv=rng.uniform(-0.15, 0.15) if rng.random() < 0.5 else 0.0,
                            soft=rng.uniform(0.3, 1.0), dark=rng.uniform(0.3, 0.6), reach=rng.uniform(1.2, 2.2))
    if rng.random() < 0.1:
        it['occ'] = dict(kind='blob' if rng.random() < 0.5 else 'bar', corner=int(rng.integers(4)),
                         a=rng.uniform(0.15, 0.35), b=rng.uniform(0.15, 0.35), shift=rng.uniform(-0.15, 0.05),
                         depth=rng.uniform(0.1, 0.3), angle=rng.uniform(-90, 90),
                         length=rng.uniform(0.8, 1.6), soft=rng.uniform(0.5, 2.5),   # out of focus
                         col=to_lin(rng.uniform(10, 50) if rng.random() < 0.5 else rng.uniform(60, 200)))
    return it


def place(rng, items, boxes):
    """Pick image centres: fully inside for normal plates, 30-90 % of the marker inside for
    `cut` ones; plates never overlap. Shrinks a plate that does not fit, drops it at last."""
    for it in items:
        side = it['side']
        for attempt in range(200):
            if attempt and attempt % 50 == 0:
                side *= 0.8
            c = [rng.uniform(side, W - side), rng.uniform(side, H - side)]
            if it['cut']:                    # centre near one image edge, either side of it
                edge, off = int(rng.integers(4)), rng.uniform(-0.4, 0.4) * side
                c[edge // 2] = -0.5 + off if edge % 2 == 0 else (W, H)[edge // 2] - 0.5 - off
            hm, dist = homography(it, c, side)
            quad, pq = project(hm, UNIT), project(hm, rect(it['ext']))
            if np.any(project(hm, rect(it['ext']), True) < 0.25 * dist):
                continue
            vis = visible_fraction(quad)
            if it['cut'] and not 0.3 <= vis <= 0.9:
                continue
            if not it['cut'] and (quad.min() < 1 or quad[:, 0].max() > W - 2 or quad[:, 1].max() > H - 2):
                continue
            b = bbox(pq, 4)
            if any(overlap(b, o) for o in boxes):
                continue
            it['centre'], it['side'] = c, side
            boxes.append(b)
            break
    return [it for it in items if 'centre' in it]


# ---------------------------------------------------------------- rendering
def render(fr, items, bg, rng):
    """Background, machine faces, plates, occluders, shadows, lighting, camera; returns the
    8-bit image, ground-truth markers and per-marker diagnostics."""
    img = bg.copy()
    poses = []
    for it in items:
        hm, dist = homography(it, it['centre'], it['side'])
        poses.append((hm, dist, project(hm, UNIT), project(hm, rect(it['ext']))))
    plates, faces = [bbox(pq) for *_, pq in poses], []
    for i, (it, (hm, dist, quad, pq)) in enumerate(zip(items, poses)):
        f, e = it['face'], it['ext']
        if f is None:
            continue
        ext = (e[0] - f['grow'][0], e[1] - f['grow'][1], e[2] + f['grow'][2], e[3] + f['grow'][3])
        if np.any(project(hm, rect(ext), True) < 0.25 * dist):
            continue
        fb = bbox(project(hm, rect(ext)))
        if any(overlap(fb, o) for o in faces + plates[:i] + plates[i + 1:]):
            continue                         # a face never covers another plate or face
        faces.append(fb)
        res = 24
        cov = np.zeros((int((ext[3] - ext[1]) * res), int((ext[2] - ext[0]) * res)), np.float32)
        b0 = int((e[1] - ext[1]) * res * f['band_pos'])          # conveyor band above the plate
        cov[max(b0 - res // 4, 0):b0 + res // 4] = 1
        warp_layer(img, cov, ext, hm, f['body'], f['band'], 2)
    for it, (hm, dist, quad, pq) in zip(items, poses):
        warp_layer(img, it['tex'], it['ext'], hm, it['plate'], it['ink'], 4 if it['side'] < 120 else 3)
    occ_union = np.zeros((H, W), np.float32)
    shade = np.linspace(0.8, 1.2, W, dtype=np.float32)[None, :, None]
    for it, (hm, dist, quad, pq) in zip(items, poses):
        if it['occ'] is not None:
            m = cv2.GaussianBlur(occluder_mask(it['occ'], quad, it['side']), (0, 0), it['occ']['soft'])
            occ_union = np.maximum(occ_union, m)
            img[:] = img * (1 - m[..., None]) + it['occ']['col'] * shade * m[..., None]
    shadows = np.ones((H, W), np.float32)   # may also fall on neighbouring plates
    for it, (hm, dist, quad, pq) in zip(items, poses):
        if it['shadow'] is not None:
            apply_shadow(shadows, it['shadow'], quad, pq, it['side'])
    ys, xs = np.mgrid[0:H, 0:W].astype(np.float32)             # lighting: ramp and vignette
    g = fr['light']
    ramp = 1 + g[1] * ((xs - PP[0]) * math.cos(g[2]) + (ys - PP[1]) * math.sin(g[2])) / W
    vig = 1 - g[3] * ((xs - PP[0]) ** 2 + (ys - PP[1]) ** 2) / (PP[0] ** 2 + PP[1] ** 2)
    img *= (g[0] * np.clip(ramp, 0.2, 2) * vig * shadows)[..., None]
    out = camera(img, fr, rng)
    gt, details = [], []
    for it, (hm, dist, quad, pq) in zip(items, poses):
        vis = visible_fraction(quad)
        if it['kind'][0] != 'marker' or vis <= 0.02:
            continue
        mm = aa_mask(lambda m: cv2.fillPoly(m, [fixed(quad)], 255, cv2.LINE_AA, 4))
        occ = float(np.minimum(mm, occ_union).sum()) > 0.005 * max(float(mm.sum()), 1)
        mid = int(it['kind'][1])
        gt.append(dict(id=mid, whitelisted=mid in RCLL_SET, cut=bool(vis < 0.999), occluded=bool(occ),
                       corners=[[round(float(x), 3), round(float(y), 3)] for x, y in quad]))
        details.append(dict(id=mid, shadow=bool((mm * (1 - shadows)).max() > 0.1), low_contrast=it['low'],
                            margin=round(it['margin'], 3), tilt=round(math.degrees(it['tilt']), 1)))
    return out, gt, details


def frame_params(rng, condition, mix=False):
    fr = dict(condition=condition, motion_length=0.0, motion_angle=0.0, defocus_radius=0.0,
              grey=bool(rng.random() < 0.25), lens=rng.uniform(0.3, 0.55),
              noise0=rng.uniform(1.5, 4.5), noise_gain=rng.uniform(0.01, 0.08),
              salt=rng.uniform(1e-5, 2e-4), quality=int(rng.integers(50, 96)),
              light=(rng.uniform(0.8, 1.25), rng.uniform(0, 0.9), rng.uniform(0, 2 * math.pi),
                     rng.uniform(0.1, 0.45)))
    if condition == 'negative':              # negatives get any camera state
        condition = ['sharp', 'motion', 'defocus'][int(rng.choice(3, p=[0.5, 0.3, 0.2]))]
    if condition == 'motion':                # mixed frames: blur that spares only large markers
        fr['motion_length'] = rng.uniform(5, 12) if mix else rng.uniform(4, 40)
        fr['motion_angle'] = rng.uniform(0, 180)
    elif condition == 'defocus':
        fr['defocus_radius'] = rng.uniform(1.5, 2.5) if mix else rng.uniform(1.5, 6)
    return fr


def frame_items(rng, condition, mix):
    items, used = [], set()
    if condition == 'negative':              # foreign markers and code-less look-alikes only
        kinds = [('marker', some_id(rng, 0, used)) for _ in range(int(rng.integers(0, 3)))]
        kinds += [distractor_kind(rng) for _ in range(int(rng.integers(0, 4)))]
        items = [make_item(rng, k, sample_side(rng)) for k in kinds]
    elif mix:                                # one large readable marker next to small ones
        items.append(make_item(rng, ('marker', some_id(rng, 1, used)), rng.uniform(130, 220)))
        items += [make_item(rng, ('marker', some_id(rng, 0.8, used)), rng.uniform(20, 34))
                  for _ in range(int(rng.integers(1, 4)))]
    else:
        for k in range(int(rng.choice([1, 2, 3, 4], p=[0.25, 0.3, 0.25, 0.2]))):
            items.append(make_item(rng, ('marker', some_id(rng, 1 if k == 0 else 0.85, used)), sample_side(rng)))
            items[-1]['cut'] = bool(rng.random() < 0.12)
        if rng.random() < 0.1:
            items.append(make_item(rng, distractor_kind(rng), sample_side(rng)))
    return items


def camera_pass(rng, bgs, seq, kind, n):
    """A camera pan past fixed plates: the whole scene (background included) shifts along a
    smooth path with zero velocity at both ends and zooms slightly. Motion blur follows the
    velocity (direction of travel), or, in a focus-hunting pass, defocus rises and falls."""
    used = set()
    items = [make_item(rng, ('marker', some_id(rng, 1 if k == 0 else 0.8, used)), sample_side(rng))
             for k in range(int(rng.integers(1, 4)))]
    path = lambda t: t - np.sin(2 * np.pi * t) / (2 * np.pi)           # noqa: E731
    ts = np.linspace(0, 1, n)
    for _ in range(500):                     # centres must stay in the image all along
        for it in items:
            it.pop('centre', None)
        if len(place(rng, items, [])) < len(items):
            continue
        ang = rng.uniform(0, 2 * math.pi)
        disp = np.array([math.cos(ang), math.sin(ang)]) * (
            rng.uniform(250, 650) if kind == 'motion' else rng.uniform(60, 200))
        zoom = rng.uniform(-0.15, 0.15)
        cs, sides = np.array([it['centre'] for it in items]), np.array([it['side'] for it in items])
        grp, m = cs.mean(0), 0.1 * sides[:, None]
        ct = grp + (cs - grp) * (1 + zoom * ts)[:, None, None] + disp * path(ts)[:, None, None]
        if np.all(ct >= m) and np.all(ct <= np.array([W - 1, H - 1]) - m):
            break
    base = frame_params(rng, 'sharp')
    peak = rng.uniform(12, 40) if kind == 'motion' else rng.uniform(2.5, 6)
    pad = np.ceil(np.abs(disp)).astype(int) + 4
    canvas = bgs.get(rng, W + pad[0], H + pad[1], wide=True)
    frames = []
    for t in ts:
        shift = disp * path(t)
        for it, c0, s0 in zip(items, cs, sides):
            it['centre'], it['side'] = grp + (c0 - grp) * (1 + zoom * t) + shift, s0 * (1 + zoom * t)
        fr = dict(base, condition='sharp')
        ln = peak * (1 - math.cos(2 * math.pi * t)) / 2 if kind == 'motion' else 0.0
        r = peak * math.sin(math.pi * t) ** 2 if kind != 'motion' else 0.0
        if ln >= 4:
            fr.update(condition='motion', motion_length=ln,
                      motion_angle=math.degrees(math.atan2(disp[1], disp[0])) % 180)
        elif r >= 1.5:
            fr.update(condition='defocus', defocus_radius=r)
        # the background window slides against the scene shift
        ox = int(np.clip(round((pad[0] - 4) * (disp[0] > 0) + 2 - shift[0]), 0, pad[0]))
        oy = int(np.clip(round((pad[1] - 4) * (disp[1] > 0) + 2 - shift[1]), 0, pad[1]))
        frames.append((fr, [dict(it) for it in items], np.ascontiguousarray(canvas[oy:oy + H, ox:ox + W]), seq))
    return frames


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('outdir')
    ap.add_argument('--seed', type=int, required=True)
    ap.add_argument('--frames', type=int, default=100, help='independent frames; passes come on top')
    ap.add_argument('--passes', type=int, default=6, help='camera passes (sequence 1..P)')
    ap.add_argument('--pass-length', type=int, default=10)
    ap.add_argument('--backgrounds', default='/usr/share/doc/opencv-doc/examples/data')
    a = ap.parse_args()
    rng = np.random.default_rng(a.seed)
    bgs = Backgrounds(a.backgrounds)
    os.makedirs(os.path.join(a.outdir, 'frames'), exist_ok=True)

    n = a.frames                             # exact condition shares, shuffled
    conds = ['sharp'] * round(0.3 * n) + ['motion'] * round(0.4 * n) + ['defocus'] * round(0.25 * n)
    conds = (conds + ['negative'] * n)[:n]
    jobs = []
    for cond in [conds[i] for i in rng.permutation(n)]:
        mix = cond in ('motion', 'defocus') and rng.random() < 0.2
        fr, boxes = frame_params(rng, cond, mix), []
        items = place(rng, frame_items(rng, cond, mix), boxes)
        if cond != 'negative' and not any(it['kind'][0] == 'marker' and it['kind'][1] in RCLL_SET
                                          for it in items):
            items += place(rng, [make_item(rng, ('marker', int(rng.choice(RCLL))), 30.0)], boxes)
        jobs.append((fr, items, bgs.get(rng), 0))
    kinds = ['motion', 'motion', 'defocus']  # two of three passes pan fast, one hunts focus
    kinds = [kinds[i % 3] for i in rng.permutation(max(a.passes, 3))]
    for s in range(1, a.passes + 1):
        jobs += camera_pass(rng, bgs, s, kinds[s - 1], a.pass_length)

    out, extra = [], []
    for idx, (fr, items, bg, seq) in enumerate(jobs, 1):
        img, gt, det = render(fr, items, bg, rng)
        name = 'frames/F_%04d.jpg' % idx
        cv2.imwrite(os.path.join(a.outdir, name), img, [cv2.IMWRITE_JPEG_QUALITY, fr['quality']])
        out.append(dict({'file': name, 'condition': fr['condition']},
                        **{k: round(float(fr[k]), 2) for k in ('motion_length', 'motion_angle', 'defocus_radius')},
                        sequence=seq, markers=gt))
        extra.append({'file': name, 'markers': det})
    for name, doc in (('ground_truth.json', {'dictionary': 'DICT_ARUCO_ORIGINAL', 'style': 'camera2',
                                             'seed': a.seed, 'width': W, 'height': H, 'frames': out}),
                      ('render_details.json', {'seed': a.seed, 'frames': extra})):   # 2nd: diagnostics
        with open(os.path.join(a.outdir, name), 'w') as f:
            json.dump(doc, f, indent=1)


if __name__ == '__main__':
    main()
