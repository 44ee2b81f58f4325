"""The policy's mean-action network as ONNX, and under onnxruntime as the rollouts' fast
per-step actor (``OnnxActor``); ``crowdsteer export`` (deploy/export.py) writes the same graph."""

from __future__ import annotations

import io
import warnings

import numpy as np
import torch

from crowdsteer.learn.networks import MeanAction, example_observation


def export_mean_network(model, f, fold_constants: bool) -> tuple[str, ...]:
    """Write ``model.mean`` as ONNX to ``f`` (a path or a binary buffer); returns its inputs."""
    wrapper = MeanAction(model).eval()
    example = example_observation(model, 1, model.num_beams, model.depth_shape)
    with torch.no_grad():
        torch.onnx.export(
            wrapper,
            tuple(example[k] for k in wrapper.keys),
            f,
            input_names=list(wrapper.keys),
            output_names=["action"],
            dynamic_axes={**{k: {0: "batch"} for k in wrapper.keys}, "action": {0: "batch"}},
            opset_version=17,
            dynamo=False,
            do_constant_folding=fold_constants,
        )
    return wrapper.keys


class OnnxActor:
    """``model.mean`` run by onnxruntime, for the rollouts' per-step batch-1 calls.

    On the 2-core CPU a batch-1 call of crowdsteer-cpu's actor takes ~0.27 ms here against
    ~0.8 ms for the TorchScript trace (``networks.traced_mean``): the convolutions are tiny and
    the cost is per-op overhead. The graph is exported once, without constant folding, so that
    every weight stays an initializer named after its parameter; :meth:`sync` writes ``model``'s
    current weights into those initializers and rebuilds the InferenceSession (~6 ms); it must
    follow each ``load_state_dict``. (Overriding them through ``SessionOptions.add_initializer`` was
    tried: outputs then drifted ~1e-5 from PyTorch's, as if some weights stayed stale.) Means
    agree with PyTorch's to float32 rounding (~3e-8 here).
    """

    def __init__(self, model, threads: int = 1):
        import onnx

        self.threads = threads
        buf = io.BytesIO()
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            self.keys = export_mean_network(model, buf, fold_constants=False)
        self._proto = onnx.load_from_string(buf.getvalue())
        wrapper = MeanAction(model)  # its tensor names are the initializers' names
        tensors = dict(wrapper.named_parameters()) | dict(wrapper.named_buffers())
        names = [i.name for i in self._proto.graph.initializer]
        unknown = [n for n in names if n not in tensors]
        if unknown:
            raise RuntimeError(f"ONNX initializers without a model tensor: {unknown}")
        self._tensors = {n: tensors[n] for n in names}
        self.sync()

    def sync(self) -> None:
        """Rebuild the InferenceSession from the model's current weights."""
        import onnxruntime as ort
        from onnx import numpy_helper

        for init in self._proto.graph.initializer:
            array = self._tensors[init.name].detach().cpu().numpy()
            init.CopyFrom(numpy_helper.from_array(array, init.name))
        opts = ort.SessionOptions()
        opts.intra_op_num_threads = opts.inter_op_num_threads = self.threads
        self._ort = ort.InferenceSession(
            self._proto.SerializeToString(), opts, providers=["CPUExecutionProvider"]
        )

    def __call__(self, obs: dict[str, torch.Tensor]) -> torch.Tensor:
        """Action mean (B, 2) of normalized observations with a batch dimension."""
        feed = {k: np.ascontiguousarray(obs[k].numpy(), np.float32) for k in self.keys}
        return torch.from_numpy(self._ort.run(None, feed)[0])
