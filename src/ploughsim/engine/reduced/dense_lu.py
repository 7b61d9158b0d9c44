r"""LU factors of Newton's small dense iteration matrix, kept, and solves with them (compiled).

Modified Newton keeps its iteration matrix :math:`A = \partial r/\partial x` for many
steps, so its factors are kept with it: :func:`lu_factor` overwrites :math:`A` with the
Doolittle factors of :math:`P A = L U` (partial pivoting by rows, :math:`L` unit lower
triangular below the diagonal, :math:`U` on and above it; Golub & Van Loan 2013, *Matrix
Computations*, 4th ed., algorithm 3.4.1) and each correction is then one forward and one
back substitution (:func:`lu_solve`, :math:`O(n^2)`) instead of a fresh
``np.linalg.solve`` (a copy, an :math:`O(n^3)` factorisation and LAPACK's call overhead
every iteration). Plain loops: the system is 11 x 11, far below where blocked BLAS pays.

The row interchanges are stored as floats (``pivots[k]`` is the row swapped with row k
at stage k), so they can live in the float array the engine already keeps with the
matrix (:func:`ploughsim.engine.reduced.compiled_step.iteration_storage`).
"""

from __future__ import annotations

from ploughsim.engine.reduced.compiled import compiled, compiled_inline


@compiled
def lu_factor(matrix, pivots) -> bool:
    """Overwrite ``matrix`` (n, n) with its LU factors, ``pivots`` (n,) with the row swaps.

    Returns False (and leaves partial factors) when a pivot column is exactly zero: the
    matrix is singular and cannot be used.
    """
    size = matrix.shape[0]
    for stage in range(size):
        row = stage
        largest = abs(matrix[stage, stage])
        for candidate in range(stage + 1, size):
            magnitude = abs(matrix[candidate, stage])
            if magnitude > largest:
                row, largest = candidate, magnitude
        pivots[stage] = row
        if not largest > 0.0:  # zero, or NaN: no usable pivot
            return False
        if row != stage:
            for column in range(size):
                held = matrix[stage, column]
                matrix[stage, column] = matrix[row, column]
                matrix[row, column] = held
        pivot = matrix[stage, stage]
        for below in range(stage + 1, size):
            multiplier = matrix[below, stage] / pivot
            matrix[below, stage] = multiplier
            if multiplier != 0.0:
                for column in range(stage + 1, size):
                    matrix[below, column] -= multiplier * matrix[stage, column]
    return True


@compiled_inline
def lu_solve(factors, pivots, right_hand_side, solution) -> None:
    """``solution`` = A^-1 ``right_hand_side`` from :func:`lu_factor`'s factors and swaps."""
    size = factors.shape[0]
    for index in range(size):
        solution[index] = right_hand_side[index]
    for stage in range(size):
        row = int(pivots[stage])
        if row != stage:
            held = solution[stage]
            solution[stage] = solution[row]
            solution[row] = held
    for row in range(size):  # L y = P b, L unit lower
        total = solution[row]
        for column in range(row):
            total -= factors[row, column] * solution[column]
        solution[row] = total
    for row in range(size - 1, -1, -1):  # U x = y
        total = solution[row]
        for column in range(row + 1, size):
            total -= factors[row, column] * solution[column]
        solution[row] = total / factors[row, row]
