#!/usr/bin/python3
"""OpenCV DNN peer of tests/bench/infer: the same network, weights and input.

Builds the network of tools/peers/infer_torch.py (same exported weights), writes
it as ONNX with torch.onnx.export (no onnx package needed), loads it with
cv2.dnn.readNetFromONNX, checks its output against ours and times one
inference on one thread (cv2.setNumThreads(1), OpenCV backend, CPU target).
The spatial softmax is expressed as softmax + a MatMul with the (HW x 2)
coordinate table. Prints one JSON line.

  /usr/bin/python3 tools/peers/infer_opencv_dnn.py /tmp/net/net_224x224x3 [--runs 500]
"""
import argparse
import json
import os
import sys
import tempfile

import cv2
import numpy as np
import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import infer_torch  # noqa: E402


class Exportable(torch.nn.Module):
    """infer_torch.Net with ONNX-friendly spatial softmax (float image input)."""

    def __init__(self, net, c_in, h, w):
        super().__init__()
        self.net = net
        x = torch.zeros(1, c_in, h, w)
        with torch.no_grad():
            for conv in net.convs:
                x = conv(x)
        _, c, oh, ow = x.shape
        xs = torch.linspace(-1.0, 1.0, ow).repeat(oh)
        ys = torch.linspace(-1.0, 1.0, oh).repeat_interleave(ow)
        self.register_buffer("coords", torch.stack([xs, ys], 1))  # (HW, 2)
        self.c, self.hw = c, oh * ow
        # (Also why the normalisation is one affine map: mean and std are often equal.)
        self.register_buffer("scale", 1.0 / (255.0 * net.std))
        self.register_buffer("shift", net.mean / net.std)
        # torch.onnx.export merges equal initializers (e.g. two all-zero biases)
        # into an Identity node, which OpenCV 4.6 cannot import: drop zero biases.
        for lin in net.dense:
            if not torch.any(lin.bias):
                lin.bias = None

    def forward(self, image):  # (1, C, H, W) float, 0..255
        net = self.net
        x = image * self.scale - self.shift  # = (image / 255 - mean) / std
        for conv in net.convs:
            x = torch.relu(conv(x))
        s = torch.softmax(x.reshape(1, self.c, self.hw) / net.temperature, dim=2)
        e = torch.matmul(s, self.coords)  # (1, C, 2): [ex_c, ey_c]
        feat = e.transpose(1, 2).reshape(1, 2 * self.c)
        y = torch.cat([feat, net.robot], dim=1)
        y = torch.relu(net.dense[0](y))
        y = torch.relu(net.dense[1](y))
        return net.dense[2](y)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("net", help="path prefix of the exported net (without .txt/.bin)")
    ap.add_argument("--runs", type=int, default=500)
    args = ap.parse_args()
    cv2.setNumThreads(1)
    torch.set_num_threads(1)
    t = infer_torch.load(args.net)
    h, w, c = t["image"].shape
    model = Exportable(infer_torch.Net(t).eval(), c, h, w).eval()
    image = np.ascontiguousarray(t["image"].transpose(2, 0, 1)[None]).astype(np.float32)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "net.onnx")
        torch.onnx.export(model, torch.from_numpy(image), path, opset_version=11,
                          input_names=["image"], output_names=["out"])
        dnn = cv2.dnn.readNetFromONNX(path)
    dnn.setPreferableBackend(cv2.dnn.DNN_BACKEND_OPENCV)
    dnn.setPreferableTarget(cv2.dnn.DNN_TARGET_CPU)

    def run():
        dnn.setInput(image)
        return dnn.forward()

    out = run()
    timing = infer_torch.time_calls(run, args.runs)
    print(json.dumps({
        "peer": f"OpenCV DNN {cv2.__version__}",
        "net": args.net.rsplit("/", 1)[-1],
        **timing,
        "gflop": t["flops"] * 1e-9,
        "output_err": infer_torch.rel_err(out, t["expected.output"]),
    }))


if __name__ == "__main__":
    sys.exit(main())
