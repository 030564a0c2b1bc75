"""d %: the Table 1 relation, the group helper, and every validation error."""

import numpy as np
import pytest

from meshlines.metrics import distance_percent, distance_percent_by_group


def test_table_one_values():
    # docs/method.md §3.1 [CHECKED]: 0.82 / 1.40 = 58.57 %, 0.82 / 3.86 = 21.24 %, 0.41 / 3.92 = 10.46 %
    assert distance_percent(0.82, 1.40) == pytest.approx(58.5714, abs=1e-4)
    assert distance_percent(0.82, 3.86) == pytest.approx(21.2435, abs=1e-4)
    assert distance_percent(0.41, 3.92) == pytest.approx(10.4592, abs=1e-4)
    assert distance_percent(3.92, 3.92) == 100.0
    assert isinstance(distance_percent(1, 2), float)


def test_arrays_broadcast():
    out = distance_percent([0.0, 1.0, 2.0], [2.0, 4.0, 8.0])
    np.testing.assert_allclose(out, [0.0, 25.0, 25.0])
    np.testing.assert_allclose(distance_percent(np.array([[1.0], [2.0]]), [1.0, 4.0]), [[100, 25], [200, 50]])


@pytest.mark.parametrize("d0", [0.0, -1.0, np.nan, np.inf, [1.0, 0.0]])
def test_invalid_reference(d0):
    with pytest.raises(ValueError, match="^d_geodesic:"):
        distance_percent(1.0, d0)


@pytest.mark.parametrize("d", [-0.1, np.nan, np.inf, [0.2, -1.0]])
def test_invalid_distance(d):
    with pytest.raises(ValueError, match="^d:"):
        distance_percent(d, 1.0)


def test_shapes_that_do_not_broadcast():
    with pytest.raises(ValueError, match="^d, d_geodesic:"):
        distance_percent([1.0, 2.0, 3.0], [1.0, 2.0])
    with pytest.raises(TypeError, match="^d:"):
        distance_percent("far", 1.0)


def test_by_group_known_answer():
    values = [0.82, 1.40, 3.86, 0.82, 0.41, 3.92]
    groups = ["g1", "g1", "g2", "g2", "g3", "g3"]
    is_ref = [False, True, True, False, False, True]
    out = distance_percent_by_group(values, groups, is_ref)
    np.testing.assert_allclose(out, [100 * 0.82 / 1.40, 100, 100, 100 * 0.82 / 3.86, 100 * 0.41 / 3.92, 100])


def test_by_group_with_key_columns_and_nan_rows():
    # (#iteration, delta, noise) columns; a failed run (NaN) stays NaN
    keys = [(20, 0.25, 0.0), (20, 0.25, 0.0), (20, 0.75, 0.0), (20, 0.75, 0.0), (20, 0.25, 0.0)]
    values = [2.0, 1.0, 4.0, 1.0, np.nan]
    is_ref = np.array([True, False, True, False, False])
    out = distance_percent_by_group(values, keys, is_ref)
    np.testing.assert_allclose(out[:4], [100, 50, 100, 25])
    assert np.isnan(out[4])
    # mixed, unorderable labels are still grouped
    mixed = np.array(["a", 1, "a", 1, "a"], dtype=object)
    ref_mixed = [True, True, False, False, False]
    out = distance_percent_by_group([2.0, 4.0, 1.0, 1.0, 3.0], mixed, ref_mixed)
    np.testing.assert_allclose(out, [100, 100, 50, 25, 150])


def test_by_group_errors():
    with pytest.raises(ValueError, match=r"^is_reference: no reference row in 1 group\(s\), e.g. \['b'\]"):
        distance_percent_by_group([1.0, 2.0, 3.0], ["a", "a", "b"], [True, False, False])
    several = r"^is_reference: several reference rows in 1 group\(s\), e.g. \['a'\]"
    with pytest.raises(ValueError, match=several):
        distance_percent_by_group([1.0, 2.0, 3.0], ["a", "a", "b"], [True, True, True])
    with pytest.raises(ValueError, match="^values: reference values must be finite and > 0"):
        distance_percent_by_group([0.0, 2.0], ["a", "a"], [True, False])
    with pytest.raises(ValueError, match="^values: reference values must be finite and > 0"):
        distance_percent_by_group([np.nan, 2.0], ["a", "a"], [True, False])
    with pytest.raises(ValueError, match="^values: distances must be"):
        distance_percent_by_group([1.0, -2.0], ["a", "a"], [True, False])
    with pytest.raises(ValueError, match="^values: expected a 1-D"):
        distance_percent_by_group([[1.0, 2.0]], ["a", "a"], [True, False])
    with pytest.raises(ValueError, match="^groups:"):
        distance_percent_by_group([1.0, 2.0], ["a"], [True, False])
    with pytest.raises(ValueError, match="^is_reference: expected shape"):
        distance_percent_by_group([1.0, 2.0], ["a", "a"], [True])
    with pytest.raises(ValueError, match="^is_reference: expected booleans"):
        distance_percent_by_group([1.0, 2.0], ["a", "a"], [1, 0])
