#!/usr/bin/python3
"""Trains the small marker detector that `assist`'s tests and the README's assist figures use.

It is trained the way a team trains its first model: on MarkerLabel's own export of automatic
ArUco labels (no ground truth), here of the camera-like demo set, seeds 11-22. The result is an
Ultralytics-layout detect model: output [1, 4 + nc, N] (cx, cy, w, h in input pixels, then class
scores), metadata `names`, `imgsz`, `task`, `stride`, like `yolo export format=onnx` writes, so
MarkerLabel reads it through the same path as a YOLOv8 model. It is small (about 250 k
parameters, one stride-8 head fed by a stride-16 branch) so that two CPU cores train it in
minutes with Debian's python3-torch; a real YOLO trains better. Regenerate (Debian packages
python3-torch python3-onnx python3-opencv; the build and the tests only use the committed .onnx):

    tests/data/assist/make_marker_model.sh /tmp/assist-train tests/data/assist
"""
import argparse
import glob
import os
import random
import time

import cv2
import numpy as np
import onnx
import torch
import torch.nn as nn
import torch.nn.functional as F

H, W = 336, 576  # imgsz [h, w]: a 1280x720 frame at scale 0.45, padded to the head's stride
STRIDE = 8
GH, GW = H // STRIDE, W // STRIDE


def letterbox(img):
    """As MarkerLabel's OnnxDetector (and Ultralytics) do: fit, centre, pad with grey 114."""
    h, w = img.shape[:2]
    r = min(W / w, H / h)
    nw, nh = max(1, round(w * r)), max(1, round(h * r))
    left, top = round((W - nw) / 2 - 0.1), round((H - nh) / 2 - 0.1)
    out = np.full((H, W, 3), 114, np.uint8)
    out[top:top + nh, left:left + nw] = cv2.resize(img, (nw, nh), interpolation=cv2.INTER_LINEAR)
    return out, r, left, top


def read_names(data_yaml):
    names, inside = {}, False
    for line in open(data_yaml, encoding="utf-8"):
        if line.startswith("names:"):
            inside = True
            continue
        if inside:
            if not line.startswith(" "):
                break
            key, value = line.strip().split(":", 1)
            names[int(key)] = value.strip().strip("'\"")
    return names


CROP_H, CROP_W = 160, 256  # training crops: five times the steps of whole frames per second
IGNORE = -2  # cells on a marker the crop cuts: neither marker nor background


def assign(boxes, classes, gh=GH, gw=GW, cut=()):
    """FCOS-style targets: a cell is positive for the smallest box whose centre region holds it."""
    ys, xs = np.mgrid[0:gh, 0:gw]
    cx, cy = (xs + 0.5) * STRIDE, (ys + 0.5) * STRIDE
    cls = np.full((gh, gw), -1, np.int64)
    target = np.zeros((gh, gw, 4), np.float32)
    best_area = np.full((gh, gw), np.inf)
    for x1, y1, x2, y2 in cut:
        cls[(cx >= x1) & (cx <= x2) & (cy >= y1) & (cy <= y2)] = IGNORE
    for (x1, y1, x2, y2), c in zip(boxes, classes):
        bw, bh = x2 - x1, y2 - y1
        rx, ry = max(0.3 * bw, 1.5 * STRIDE / 2), max(0.3 * bh, 1.5 * STRIDE / 2)
        mx, my = (x1 + x2) / 2, (y1 + y2) / 2
        inside = (np.abs(cx - mx) <= rx) & (np.abs(cy - my) <= ry) & (bw * bh < best_area)
        cls[inside] = c
        target[inside] = (x1, y1, x2, y2)
        best_area[inside] = bw * bh
    return cls.reshape(-1), target.reshape(-1, 4)


def load_split(root, split):
    images, cls_targets, box_targets = [], [], []
    for path in sorted(glob.glob(os.path.join(root, "images", split, "*"))):
        img = cv2.imread(path)
        if img is None:
            continue
        boxed, r, left, top = letterbox(img)
        label = os.path.join(root, "labels", split, os.path.splitext(os.path.basename(path))[0] + ".txt")
        boxes, classes = [], []
        if os.path.exists(label):
            for line in open(label):
                parts = line.split()
                if len(parts) < 5:
                    continue
                c, x, y, w, h = int(parts[0]), *map(float, parts[1:5])
                ih, iw = img.shape[:2]
                x, y, w, h = x * iw * r + left, y * ih * r + top, w * iw * r, h * ih * r
                boxes.append((x - w / 2, y - h / 2, x + w / 2, y + h / 2))
                classes.append(c)
        images.append(boxed[:, :, ::-1].copy())  # RGB, HWC
        cls_targets.append(np.array(classes, np.int64))
        box_targets.append(np.array(boxes, np.float32).reshape(-1, 4))
    return images, cls_targets, box_targets


def random_affine(image, boxes, rng):
    """Scale 0.7-1.3 and shift up to a fifth of the frame; boxes follow, those leaving are dropped."""
    s = rng.uniform(0.7, 1.3)
    tx, ty = rng.uniform(-0.2, 0.2) * W, rng.uniform(-0.2, 0.2) * H
    m = np.array([[s, 0, (1 - s) * W / 2 + tx], [0, s, (1 - s) * H / 2 + ty]], np.float32)
    out = cv2.warpAffine(image, m, (W, H), flags=cv2.INTER_LINEAR, borderValue=(114, 114, 114))
    b = boxes.copy()
    b[:, [0, 2]] = b[:, [0, 2]] * s + m[0, 2]
    b[:, [1, 3]] = b[:, [1, 3]] * s + m[1, 2]
    inside = (b[:, 0] >= 0) & (b[:, 1] >= 0) & (b[:, 2] <= W) & (b[:, 3] <= H)
    return out, b, inside


def crop(img, b, keep, rng):
    """A CROP_H x CROP_W window, mostly around a marker; origins on the stride-16 grid."""
    if keep.any() and rng.random() < 0.85:
        x1, y1, x2, y2 = b[rng.choice(np.flatnonzero(keep))]
        ox = (x1 + x2) / 2 - CROP_W / 2 + rng.uniform(-0.3, 0.3) * CROP_W
        oy = (y1 + y2) / 2 - CROP_H / 2 + rng.uniform(-0.3, 0.3) * CROP_H
    else:
        ox, oy = rng.uniform(0, W - CROP_W), rng.uniform(0, H - CROP_H)
    ox = int(np.clip(ox, 0, W - CROP_W)) // 16 * 16
    oy = int(np.clip(oy, 0, H - CROP_H)) // 16 * 16
    shifted = b - np.array([ox, oy, ox, oy], np.float32)
    inside = keep & (shifted[:, 0] >= 0) & (shifted[:, 1] >= 0) & (shifted[:, 2] <= CROP_W) & \
        (shifted[:, 3] <= CROP_H)
    touching = keep & ~inside & (shifted[:, 2] > 0) & (shifted[:, 3] > 0) & \
        (shifted[:, 0] < CROP_W) & (shifted[:, 1] < CROP_H)
    return img[oy:oy + CROP_H, ox:ox + CROP_W], shifted, inside, shifted[touching]


def make_batch(images, classes, boxes, idx, rng, augment):
    xs, cs, ts = [], [], []
    for i in idx:
        img, b, keep = images[i], boxes[i], np.ones(len(boxes[i]), bool)
        if augment:
            img, b, keep = random_affine(img, b, rng)
            img, b, keep, cut = crop(img, b, keep, rng)
            c, t = assign(b[keep], classes[i][keep], CROP_H // STRIDE, CROP_W // STRIDE, cut)
        else:
            c, t = assign(b[keep], classes[i][keep])
        xs.append(np.ascontiguousarray(img.transpose(2, 0, 1)))
        cs.append(c)
        ts.append(t)
    return (torch.from_numpy(np.stack(xs)), torch.from_numpy(np.stack(cs)),
            torch.from_numpy(np.stack(ts)))


def conv(i, o, s=1, k=3):
    return nn.Sequential(nn.Conv2d(i, o, k, s, k // 2, bias=False), nn.BatchNorm2d(o), nn.SiLU())


class MarkerNet(nn.Module):
    def __init__(self, nc):
        super().__init__()
        self.stem = nn.Sequential(conv(3, 8, 2), conv(8, 16, 2), conv(16, 32), conv(32, 48, 2),
                                  conv(48, 48))
        self.context = nn.Sequential(conv(48, 96, 2), conv(96, 96), conv(96, 96))
        self.fuse = nn.Sequential(conv(48 + 96, 64, k=1), conv(64, 64), conv(64, 64))
        self.box = nn.Conv2d(64, 4, 1)
        self.cls = nn.Conv2d(64, nc, 1)
        nn.init.constant_(self.cls.bias, -4.6)  # a prior of 1 % per class, as in RetinaNet
        ys, xs = torch.meshgrid(torch.arange(GH), torch.arange(GW), indexing="ij")
        self.register_buffer("centres", torch.stack([(xs + 0.5) * STRIDE, (ys + 0.5) * STRIDE]).float().view(1, 2, -1))

    def forward(self, x):
        f8 = self.stem(x)
        f16 = self.context(f8)
        f = self.fuse(torch.cat([f8, F.interpolate(f16, scale_factor=2.0, mode="nearest")], 1))
        b = x.shape[0]
        centres = self.centres
        if f.shape[-2:] != (GH, GW):  # a training crop; the export is always the whole input
            ys, xs = torch.meshgrid(torch.arange(f.shape[-2]), torch.arange(f.shape[-1]), indexing="ij")
            centres = torch.stack([(xs + 0.5) * STRIDE, (ys + 0.5) * STRIDE]).float().view(1, 2, -1)
        raw = self.box(f)
        if self.training:  # keeps early steps finite; OpenCV 4.6 reads no 3-input Clip
            raw = raw.clamp(-4, 5)
        ltrb = torch.exp(raw).view(b, 4, -1) * STRIDE
        xy1 = centres - ltrb[:, :2]
        xy2 = centres + ltrb[:, 2:]
        return xy1, xy2, self.cls(f).view(b, -1, f.shape[-2] * f.shape[-1])


class Export(nn.Module):
    """The Ultralytics detect layout: [1, 4 + nc, N], boxes as cx, cy, w, h, sigmoid scores."""

    def __init__(self, net):
        super().__init__()
        self.net = net

    def forward(self, images):
        xy1, xy2, logits = self.net(images)
        return torch.cat([(xy1 + xy2) / 2, xy2 - xy1, torch.sigmoid(logits)], 1)


def giou_loss(p1, p2, t1, t2):
    inter = (torch.min(p2, t2) - torch.max(p1, t1)).clamp(min=0).prod(1)
    area_p, area_t = (p2 - p1).prod(1), (t2 - t1).prod(1)
    union = area_p + area_t - inter + 1e-6
    hull = (torch.max(p2, t2) - torch.min(p1, t1)).prod(1) + 1e-6
    return (1 - inter / union + (hull - union) / hull).sum()


def step_loss(net, images, cls_t, box_t, nc):
    xy1, xy2, logits = net(images)
    pos = cls_t >= 0
    onehot = torch.zeros_like(logits)
    b, n = torch.nonzero(pos, as_tuple=True)
    onehot[b, cls_t[b, n], n] = 1
    npos = max(1, int(pos.sum()))
    # Plain BCE, as YOLOv8 (a focal loss kept every score under 0.35 here)
    counted = (cls_t != IGNORE).unsqueeze(1).float()
    loss_cls = (F.binary_cross_entropy_with_logits(logits, onehot, reduction="none") * counted).sum() / npos
    if len(b) == 0:
        return loss_cls
    p1, p2 = xy1[b, :, n], xy2[b, :, n]
    t = box_t[b, n]
    return loss_cls + 2.0 * giou_loss(p1, p2, t[:, :2], t[:, 2:]) / npos


def photometric(batch):
    """Light, contrast and sensor noise; no flips (a mirrored marker is another ID)."""
    x = batch.float() / 255
    gain = torch.empty(x.shape[0], 1, 1, 1).uniform_(0.6, 1.4)
    bias = torch.empty(x.shape[0], 1, 1, 1).uniform_(-0.15, 0.15)
    x = (x - 0.5) * gain + 0.5 + bias
    x = x + torch.randn_like(x) * torch.empty(x.shape[0], 1, 1, 1).uniform_(0, 0.04)
    return x.clamp(0, 1)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dataset", help="a MarkerLabel export (data.yaml, images/, labels/)")
    ap.add_argument("out", help="the .onnx file to write")
    ap.add_argument("--epochs", type=int, default=90)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    random.seed(args.seed)
    np.random.seed(args.seed)
    torch.manual_seed(args.seed)
    torch.set_num_threads(max(1, os.cpu_count() or 1))
    names = read_names(os.path.join(args.dataset, "data.yaml"))
    nc = len(names)
    images, classes, boxes = load_split(args.dataset, "train")
    rng = np.random.default_rng(args.seed)
    print(f"{len(images)} training images, {sum(len(c) for c in classes)} markers, {nc} classes", flush=True)
    net = MarkerNet(nc)
    print(f"{sum(p.numel() for p in net.parameters())} parameters", flush=True)
    batch = 32
    steps = args.epochs * ((len(images) + batch - 1) // batch)
    opt = torch.optim.AdamW(net.parameters(), lr=3e-3, weight_decay=5e-4)
    sched = torch.optim.lr_scheduler.OneCycleLR(opt, max_lr=3e-3, total_steps=steps, pct_start=0.1)
    for epoch in range(args.epochs):
        net.train()
        order = torch.randperm(len(images))
        total, start = 0.0, time.time()
        for i in range(0, len(order), batch):
            idx = order[i:i + batch].tolist()
            x, cls_t, box_t = make_batch(images, classes, boxes, idx, rng, augment=True)
            loss = step_loss(net, photometric(x), cls_t, box_t, nc)
            opt.zero_grad()
            loss.backward()
            opt.step()
            sched.step()
            total += float(loss) * len(idx)
        print(f"epoch {epoch + 1}/{args.epochs}: loss {total / len(images):.4f} ({time.time() - start:.0f} s)", flush=True)
    net.eval()
    model = Export(net)
    torch.onnx.export(model, torch.zeros(1, 3, H, W), args.out, input_names=["images"],
                      output_names=["output0"], opset_version=12)
    m = onnx.load(args.out)
    meta = {"description": "MarkerLabel test detector (small, trained on automatic ArUco labels)",
            "author": "MarkerLabel", "task": "detect", "stride": str(STRIDE), "batch": "1",
            "imgsz": f"[{H}, {W}]", "names": repr(names)}
    for k, v in meta.items():
        entry = m.metadata_props.add()
        entry.key, entry.value = k, v
    onnx.checker.check_model(m)
    onnx.save(m, args.out)
    print(f"wrote {args.out} ({os.path.getsize(args.out)} bytes)")


if __name__ == "__main__":
    main()
