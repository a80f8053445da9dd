"""The package's front: ``__all__`` is the user's API."""

import warnings

import pytest

import sdesim


def test_every_public_name_resolves_and_internals_are_not_in_the_api():
    for name in sdesim.__all__:
        assert getattr(sdesim, name) is not None
    for internal in ("resolve", "Params", "plain_estimate", "harmonics", "StrangRotor"):
        assert internal not in sdesim.__all__


def test_an_unknown_name_is_an_attribute_error():
    with warnings.catch_warnings(), pytest.raises(AttributeError, match="no attribute 'nope'"):
        warnings.simplefilter("error")
        sdesim.nope  # noqa: B018
