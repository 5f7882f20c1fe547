#!/usr/bin/python3
"""Writes the tiny ONNX models the sweep tests run through OpenCV DNN.

Each model ignores its image: GlobalAveragePool -> Flatten -> Gemm with zero weights, so the
Gemm bias *is* the output, reshaped to the layout under test. Made with Debian's python3-onnx (apt-get install python3-onnx; the build and the tests use the
committed files and need no Python):
    /usr/bin/python3 tests/data/onnx/make_tiny_models.py tests/data/onnx
"""
import sys

import onnx
from onnx import TensorProto, helper

INPUT = 64


def model(path, values, shape, names=None, imgsz=True):
    out = len(values)
    nodes = [
        helper.make_node("GlobalAveragePool", ["images"], ["pooled"]),
        helper.make_node("Flatten", ["pooled"], ["flat"], axis=1),
        helper.make_node("Gemm", ["flat", "W", "B"], ["dense"], transB=1),
        helper.make_node("Reshape", ["dense", "shape"], ["output0"]),
    ]
    inits = [
        helper.make_tensor("W", TensorProto.FLOAT, [out, 3], [0.0] * (out * 3)),
        helper.make_tensor("B", TensorProto.FLOAT, [out], values),
        helper.make_tensor("shape", TensorProto.INT64, [len(shape)], shape),
    ]
    graph = helper.make_graph(
        nodes, "tiny",
        [helper.make_tensor_value_info("images", TensorProto.FLOAT, [1, 3, INPUT, INPUT])],
        [helper.make_tensor_value_info("output0", TensorProto.FLOAT, shape)],
        inits)
    m = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 12)])
    m.ir_version = 7
    meta = {}
    if names is not None:
        meta["names"] = names
    if imgsz:
        meta["imgsz"] = "[%d, %d]" % (INPUT, INPUT)
    for k, v in meta.items():
        entry = m.metadata_props.add()
        entry.key, entry.value = k, v
    onnx.checker.check_model(m)
    onnx.save(m, path)


def yolov8_values(candidates):
    """candidates: [(cx, cy, w, h, [scores...])] -> row-major [4 + nc, N]."""
    n = len(candidates)
    nc = len(candidates[0][4])
    rows = [[c[i] for c in candidates] for i in range(4)]
    rows += [[c[4][k] for c in candidates] for k in range(nc)]
    return [v for row in rows for v in row], [1, 4 + nc, n]


def main(out):
    candidates = [
        (32, 32, 16, 16, [0.9, 0.1]),  # class 0, kept
        (33, 32, 16, 16, [0.8, 0.0]),  # class 0, overlaps the first: suppressed by NMS
        (33, 32, 16, 16, [0.0, 0.7]),  # class 1, same place: kept (NMS is per class)
        (10, 10, 8, 8, [0.2, 0.0]),    # below the 0.25 floor
    ]
    values, shape = yolov8_values(candidates)
    names = "{0: 'C-CS1-O', 1: '102'}"
    model(out + "/tiny_yolo.onnx", values, shape, names)
    model(out + "/tiny_yolo_wrong_nc.onnx", values, shape, "{0: 'a', 1: 'b', 2: 'c'}")
    # Names no marker set knows (a COCO model): assist refuses it, naming them.
    model(out + "/tiny_foreign_names.onnx", values, shape, "{0: 'person', 1: 'bicycle'}")
    # End-to-end layout [1, N, 6]: x1, y1, x2, y2, score, class in input pixels.
    e2e = [24, 24, 40, 40, 0.9, 0, 0, 0, 8, 8, 0.1, 1, 40, 16, 56, 32, 0.6, 1]
    model(out + "/tiny_yolo_e2e.onnx", e2e, [1, 3, 6], names)
    model(out + "/tiny_bad_shape.onnx", [0.5] * 12, [1, 12], names)


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
