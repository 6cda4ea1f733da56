"""Named parameters and state as pytrees of tensors.

Controllers, approximators and the allocation hand their numbers to the control period as
NamedTuples (or frozen dataclasses) of tensors and read them by name. Only the compiled backend
flattens them, with :func:`flatten` (torch's pytree), never by hand.
"""

from __future__ import annotations

import dataclasses
from typing import Any

import torch
import torch.utils._pytree as pytree
from torch import Tensor

TreeSpec = pytree.TreeSpec
#: a NamedTuple, frozen dataclass or tuple of tensors (nested): a controller's, approximator's,
#: sensor's or estimator's parameters and state. Typed ``Any`` because its fields are each part's
#: own; what every one shares is that :func:`flatten` takes it apart and puts it back together
PyTree = Any


def _register_dataclass(cls: type) -> None:
    """Make a dataclass a pytree node: its fields are the children (idempotent)."""
    if cls in pytree.SUPPORTED_NODES:
        return
    names = [f.name for f in dataclasses.fields(cls)]

    def flat(obj: Any) -> tuple[list[Any], Any]:
        return [getattr(obj, n) for n in names], None

    def unflat(values: Any, _ctx: Any) -> Any:
        obj: Any = object.__new__(cls)  # no __init__/__post_init__: the values are tensors now
        for n, v in zip(names, values, strict=True):
            object.__setattr__(obj, n, v)
        return obj

    def flat_with_keys(obj: Any) -> tuple[list[tuple[Any, Any]], Any]:
        return [(pytree.GetAttrKey(n), getattr(obj, n)) for n in names], None

    pytree.register_pytree_node(
        cls,
        flat,
        unflat,
        serialized_type_name=f"{cls.__module__}.{cls.__qualname__}",
        flatten_with_keys_fn=flat_with_keys,
    )


def tensors(obj: Any, dtype: torch.dtype = torch.float64) -> Any:
    """``obj`` with every number a 0-d tensor and every tuple/list of numbers a 1-d tensor.

    Dataclasses keep their class (registered as pytree nodes on first use), so a law reads
    ``p.gains.kR`` whatever gains the controller defines; NamedTuples and dicts recurse.
    Strings are not allowed: they are structure, not parameters (see ``structure()``).
    """
    if isinstance(obj, Tensor):
        return obj.to(dtype)
    if isinstance(obj, bool | int | float):
        return torch.tensor(float(obj), dtype=dtype)
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        _register_dataclass(type(obj))
        values = [tensors(getattr(obj, f.name), dtype) for f in dataclasses.fields(obj)]
        return pytree.tree_unflatten(values, pytree.tree_structure(obj))
    if isinstance(obj, tuple) and hasattr(obj, "_fields"):  # NamedTuple
        return type(obj)(*(tensors(v, dtype) for v in obj))
    if isinstance(obj, tuple | list) and all(isinstance(v, int | float) for v in obj):
        return torch.tensor([float(v) for v in obj], dtype=dtype)
    if isinstance(obj, tuple | list):
        return type(obj)(tensors(v, dtype) for v in obj)
    if isinstance(obj, dict):
        return {k: tensors(v, dtype) for k, v in obj.items()}
    raise TypeError(f"cannot make a parameter tensor of {type(obj).__name__} {obj!r}")


def flatten(tree: Any) -> tuple[list[Tensor], TreeSpec]:
    """The leaves of ``tree`` in a fixed order and the spec that rebuilds it."""
    leaves, spec = pytree.tree_flatten(tree)
    bad = [type(x).__name__ for x in leaves if not isinstance(x, Tensor)]
    if bad:
        raise TypeError(f"parameters and state must hold tensors only; found {sorted(set(bad))}")
    return leaves, spec


def unflatten(leaves: list[Tensor], spec: TreeSpec) -> Any:
    return pytree.tree_unflatten(leaves, spec)


def leaf_names(tree: Any, prefix: str = "") -> list[str]:
    """A dotted name per leaf, in :func:`flatten`'s order (for messages and docs)."""
    paths, _ = pytree.tree_flatten_with_path(tree)
    return [prefix + "".join(str(k) for k in path) for path, _ in paths]


def map_tensors(fn: Any, tree: Any, *rest: Any) -> Any:
    """Apply ``fn`` to every tensor leaf (leaf by leaf over ``rest``, trees of the same structure)."""
    return pytree.tree_map(fn, tree, *rest)
