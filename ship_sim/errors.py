"""Errors a user can cause: each carries one sentence naming the input and what was expected."""


class ShipSimError(Exception):
    """Base class: the message is one sentence meant for the user, never a traceback."""


class ParameterError(ShipSimError, ValueError):
    """A parameter (from a params file, --set, or a ROS parameter set) was refused."""


class MeshError(ShipSimError):
    """A hull mesh or weight file could not be used."""


class InstabilityError(ShipSimError):
    """The simulated state became non-finite or physically absurd."""
