"""The ``onnx`` backend: the sampler graph exported to one ONNX model and run by onnxruntime."""

from __future__ import annotations

import io
import warnings

import numpy as np
import torch

from planners.sogudiff.runtime.graph import INPUTS, SamplerGraph

ONNX_OPSET = 18


def export_onnx(graph: SamplerGraph, example: dict) -> bytes:
    """Trace ``graph`` (20 unrolled steps) to an ONNX model (bytes)."""
    args = tuple(torch.from_numpy(example[k]) for k in INPUTS)
    buf = io.BytesIO()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the TorchScript exporter's deprecation notice and tracer hints
        with torch.no_grad():
            torch.onnx.export(graph, args, buf, input_names=list(INPUTS), output_names=["samples"],
                              opset_version=ONNX_OPSET, dynamo=False, do_constant_folding=True)
    return buf.getvalue()


class OnnxRunner:
    def __init__(self, onnx_bytes: bytes, threads: int):
        import onnxruntime as ort

        so = ort.SessionOptions()
        so.intra_op_num_threads = int(threads)
        so.inter_op_num_threads = 1
        so.execution_mode = ort.ExecutionMode.ORT_SEQUENTIAL
        so.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        so.log_severity_level = 3
        self.session = ort.InferenceSession(onnx_bytes, so, providers=["CPUExecutionProvider"])
        self.names = [i.name for i in self.session.get_inputs()]

    def __call__(self, feeds: dict) -> np.ndarray:
        return self.session.run(None, {k: feeds[k] for k in self.names})[0]
