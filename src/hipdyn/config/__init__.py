"""The configuration: the one schema (``config.schema.yaml``), loading and checking, and the
expansion of parameter studies into cases.

* :mod:`.schema` -- the schema file and its checker, :class:`ConfigError`;
* :mod:`.studies` -- a study's grid of points as case overrides;
* :mod:`.resources` -- the resource estimates of a case and their bounds;
* :mod:`.loading` -- :class:`Config`, which checks a file and builds its cases, and
  :func:`load_config`, the check every entry point makes;
* :mod:`.simulators`, :mod:`.worn_cup` -- the hip simulators' inputs and the cups that wear,
  checked.
"""

from .loading import Config, case_from_dataset, case_from_record, load_config
from .schema import ConfigError, deep_merge

__all__ = ["Config", "ConfigError", "case_from_dataset", "case_from_record", "deep_merge", "load_config"]
