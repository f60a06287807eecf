"""The release version of swarmbt, in a module of its own so that code at any layer can name it
without importing the package's top (``swarmbt/__init__.py`` reaches up to :mod:`swarmbt.api`).

Not the model version (:mod:`swarmbt.model_version`), which moves with trajectories, not releases.
"""

__version__ = "0.3.0"
