"""Joints: one module per kind, each a :class:`Joint` subclass found by the kind written in
the file (``type: pin``) through :data:`REGISTRY`. See :mod:`mdof.joints.base` for the hooks a
kind implements.

    >>> joint_class("guide").__name__
    'Surface'
"""
from __future__ import annotations

from ..keys import Case, Entry, Variants
from .base import COMMON, REGISTRY, Joint, latex_name, register
from .cable import Cable
from .gear import Gear
from .link import Link
from .pin import Pin
from .rolling import Rolling
from .surface import Surface

__all__ = ["REGISTRY", "Cable", "Gear", "Joint", "Link", "Pin", "Rolling", "Surface", "entry_keys", "joint_class",
           "latex_name", "register"]


def joint_class(kind: str) -> type[Joint] | None:
    """The joint class of a kind written in a model file, or None when there is none."""
    return REGISTRY.get(kind) if isinstance(kind, str) else None


def entry_keys() -> Variants:
    """The keys of a ``joints:`` entry (:mod:`mdof.keys`), by its ``type``: the kind's ``common``
    (:data:`base.COMMON` for most) and its own ``KEYS``."""
    kinds = dict.fromkeys(REGISTRY.values())  # each class once, with its aliases
    return Variants(tuple(Case(cls.common + cls.KEYS + Entry({}, what=f"a {cls.kind} joint"), when="type",
                               equals=(cls.kind, *cls.aliases)) for cls in kinds))
