"""The errors the parameter checks raise, in a module of their own so that parameters.py and
species.py (which resolves the contact law for it) need not import each other."""


class ParameterError(ValueError):
    """A parameter value outside its allowed range, of the wrong type, or unknown."""
