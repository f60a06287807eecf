"""Batched behaviour nodes and the registry that names them.

A node is written once, batched: :meth:`Node.update` receives the rows of the robots being ticked
and returns one status per robot. Both executors call the same code -- the batched executor with
every robot at once, the py_trees executor with one robot at a time -- so a node must compute each
robot's result from that robot's own rows only (its blackboard, senses and what it heard).

Lifecycle, after py_trees: ``__init__`` takes pure configuration (validated parameters);
:meth:`Node.bind` binds to a scenario: every typed reference (:mod:`swarmbt.bt.refs`: the roles,
signals and phases a parameter names) is checked centrally, then the node's own :meth:`Node.setup`
runs the checks of other kinds; :meth:`Node.initialise` runs for robots whose previous status was
not RUNNING, just before :meth:`Node.update`; :meth:`Node.terminate` runs when a robot's status
becomes SUCCESS or FAILURE, or when a running node is interrupted (new status INVALID).

Parameters are declared as a pydantic model, ``Params``, nested in the node class: typed, with
defaults and a description per field (BehaviorTree.CPP calls these ports). A YAML tree naming an
unknown parameter or a wrong type is rejected when the scenario loads. Node authors import all of
this from :mod:`swarmbt.nodes`.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import types
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Annotated, Any, ClassVar, Literal, TypeVar, Union, get_args, get_origin

import numpy as np
from pydantic import BaseModel, ConfigDict

from swarmbt.bt.context import IndexArray, KeySpec, TickContext
from swarmbt.bt.refs import REF_KEY, field_reference, reference_errors
from swarmbt.errors import RegistryError, ScenarioError, did_you_mean


class NodeParams(BaseModel):
    """Base of every node's ``Params``: unknown keys and non-finite numbers are errors."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True, allow_inf_nan=False)


@dataclass(frozen=True)
class WorldInfo:
    """What :meth:`Node.setup` may check a node's parameters against."""

    signals: Mapping[str, str]  # name -> "gradient" | "flood"
    roles: tuple[str, ...]
    robots: int
    pullers: int
    phases: tuple[str, ...] = ()


class Node:
    """Base class of batched leaves. Subclass, set ``name``, ``kind`` and ``Params``, implement ``update``.

    ``primary`` names the parameter that may be given as a bare scalar in YAML
    (``role_is: beacon`` instead of ``role_is: {role: beacon}``).
    """

    name: ClassVar[str] = ""
    kind: ClassVar[Literal["condition", "action"]] = "action"
    primary: ClassVar[str | None] = None

    class Params(NodeParams):
        pass

    def __init__(self, params: NodeParams | None = None, *, stream: int = 0, path: str = "") -> None:
        self.params = params if params is not None else self.Params()
        self.stream = stream  # random stream of this node instance (from its place in its tree)
        self.path = path

    # -- lifecycle -------------------------------------------------------------------------------

    def bind(self, world: WorldInfo) -> None:
        """Check this node's typed references against ``world``, then run its :meth:`setup`.

        Raises the first wrong reference's ``ScenarioError`` (key path relative to the parameters);
        the tree loader reports every one of them at once (:func:`swarmbt.bt.refs.reference_errors`).
        """
        errors = reference_errors(self.params, world)
        if errors:
            raise errors[0]
        self.setup(world)

    def setup(self, world: WorldInfo) -> None:
        """Checks beyond the typed references (``at_most < at_least``) and anything resolved once per
        scenario; raise ``ScenarioError`` naming the parameter. Runs after every reference checked."""

    def blackboard_keys(self) -> dict[str, KeySpec]:
        """Keys this node reads or writes beyond the built-in ones, with dtype and default."""
        return {}

    def initialise(self, ctx: TickContext, idx: IndexArray) -> None:
        """Robots ``idx`` start this node afresh (their previous status was not RUNNING)."""

    def update(self, ctx: TickContext, idx: IndexArray) -> np.ndarray:
        """Tick robots ``idx``: return an int8 status per robot (see :mod:`swarmbt.bt.status`)."""
        raise NotImplementedError

    def terminate(self, ctx: TickContext, idx: IndexArray, new_status: int) -> None:
        """Robots ``idx`` finish (SUCCESS/FAILURE) or are interrupted (INVALID)."""

    # -- description -----------------------------------------------------------------------------

    @classmethod
    def doc(cls) -> str:
        """First paragraph of the class docstring."""
        text = (cls.__doc__ or "").strip()
        return text.split("\n\n")[0].replace("\n", " ")

    @classmethod
    def describe(cls) -> dict[str, Any]:
        """Name, kind, doc and parameters (type, default, description), for ``swarmbt behaviors``."""
        params = []
        for pname, f in cls.Params.model_fields.items():
            entry: dict[str, Any] = {
                "name": pname,
                "type": _type_name(f.annotation),
                "default": None if f.is_required() else _jsonable(f.default),
                "required": f.is_required(),
                "description": f.description or "",
            }
            ref = field_reference(f.annotation, f.metadata)
            if ref is not None:
                entry[REF_KEY] = ref.tag
            params.append(entry)
        return {
            "name": cls.name,
            "kind": cls.kind,
            "doc": cls.doc(),
            "primary": cls.primary,
            "params": params,
            "module": cls.__module__,
        }


def _jsonable(value: Any) -> Any:
    if isinstance(value, tuple):
        return list(value)
    return value


def _type_name(annotation: Any) -> str:
    """A parameter's type as a person writes it (``list[str] | None``), references shown as ``str``."""
    if annotation is None:
        return "any"
    origin = get_origin(annotation)
    if origin is Annotated:
        return _type_name(get_args(annotation)[0])
    if origin is Union or origin is types.UnionType:
        return " | ".join("None" if a is type(None) else _type_name(a) for a in get_args(annotation))
    if origin is not None and isinstance(origin, type):
        return f"{origin.__name__}[{', '.join(_type_name(a) for a in get_args(annotation))}]"
    if isinstance(annotation, type):
        return annotation.__name__
    return str(annotation).replace("typing.", "")


NodeT = TypeVar("NodeT", bound=type[Node])


class Registry:
    """Node classes by name. Third-party nodes arrive through the ``swarmbt.behaviors`` entry-point
    group (loaded on first use) or a ``package.module:Class`` reference in YAML."""

    ENTRY_POINT_GROUP = "swarmbt.behaviors"

    def __init__(self) -> None:
        self._nodes: dict[str, type[Node]] = {}
        self._loaded_builtin = False

    def register(self, cls: NodeT) -> NodeT:
        if not cls.name:
            raise RegistryError(f"{cls.__qualname__} has no 'name'")
        if not (isinstance(cls.Params, type) and issubclass(cls.Params, NodeParams)):
            raise RegistryError(f"{cls.__qualname__}.Params must subclass NodeParams")
        if cls.primary is not None and cls.primary not in cls.Params.model_fields:
            raise RegistryError(f"{cls.__qualname__}.primary names no parameter: {cls.primary}")
        other = self._nodes.get(cls.name)
        if other is not None and other is not cls:
            raise RegistryError(f"node name '{cls.name}' registered twice ({other.__module__}, {cls.__module__})")
        self._nodes[cls.name] = cls
        return cls

    def _ensure_loaded(self) -> None:
        if self._loaded_builtin:
            return
        self._loaded_builtin = True
        importlib.import_module("swarmbt.behaviors")
        for ep in importlib.metadata.entry_points(group=self.ENTRY_POINT_GROUP):
            obj = ep.load()
            if isinstance(obj, type) and issubclass(obj, Node):
                self.register(obj)

    def names(self) -> list[str]:
        self._ensure_loaded()
        return sorted(self._nodes)

    def classes(self) -> list[type[Node]]:
        self._ensure_loaded()
        return [self._nodes[n] for n in sorted(self._nodes)]

    def __contains__(self, name: str) -> bool:
        self._ensure_loaded()
        return name in self._nodes or ":" in name

    def get(self, name: str, path: tuple[str | int, ...] = ()) -> type[Node]:
        """The class for ``name`` (a registered name or ``package.module:Class``)."""
        self._ensure_loaded()
        if name in self._nodes:
            return self._nodes[name]
        if ":" in name:
            return load_reference(name, path)
        raise ScenarioError(f"unknown behaviour node '{name}'", path, hint=did_you_mean(name, self._nodes))


def load_reference(ref: str, path: tuple[str | int, ...] = ()) -> type[Node]:
    """Import ``package.module:Class`` and check that it is a Node subclass."""
    module_name, _, attr = ref.partition(":")
    dotted = module_name.split(".")
    if not module_name or not attr or not all(p.isidentifier() for p in dotted) or not attr.isidentifier():
        raise ScenarioError(f"'{ref}' is not a node reference of the form 'package.module:Class'", path)
    try:
        module = importlib.import_module(module_name)
    except (ImportError, ValueError) as exc:
        raise ScenarioError(f"cannot import module '{module_name}' for node '{ref}': {exc}", path) from None
    obj = getattr(module, attr, None)
    if obj is None:
        raise ScenarioError(
            f"module '{module_name}' has no '{attr}'", path, hint=did_you_mean(attr, dir(module))
        )
    if not (isinstance(obj, type) and issubclass(obj, Node)):
        raise ScenarioError(f"'{ref}' is not a swarmbt.bt.node.Node subclass", path)
    return obj


REGISTRY = Registry()


def register(cls: NodeT) -> NodeT:
    """Class decorator: add a node class to the global registry under ``cls.name``."""
    return REGISTRY.register(cls)


StatusFn = Callable[[TickContext, IndexArray], np.ndarray]
