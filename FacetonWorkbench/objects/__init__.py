"""FeaturePython proxies of the Faceton Workbench (App side only: no GUI imports).

Module paths and class names below are stored in .FCStd files; do not move them without
leaving an alias behind.

- :class:`~.faceton.Faceton`      -- ``Part::FeaturePython``; its Placement is the pose.
- :class:`~.group.FacetonGroup`   -- ``Part::FeaturePython`` + GeoFeatureGroup extension;
  children inherit its placement; its Shape is the shell of its subtree.
- :class:`~.group.FacetonModel`   -- the root (the building); its Shape is the model's shell.
"""

from .common import role, is_faceton, is_group, is_model, root_model

__all__ = ["role", "is_faceton", "is_group", "is_model", "root_model"]
