"""Ordinary least squares for the bench scripts (plain Python, no numpy)."""


def least_squares(rows, y):
    """The coefficients x minimising sum (row . x - y)^2: the normal equations by Gauss-Jordan."""
    p = len(rows[0])
    a = [[sum(r[i] * r[j] for r in rows) for j in range(p)] for i in range(p)]
    b = [sum(r[i] * yy for r, yy in zip(rows, y)) for i in range(p)]
    for i in range(p):
        for r in range(p):
            if r != i:
                f = a[r][i] / a[i][i]
                a[r] = [a[r][c] - f * a[i][c] for c in range(p)]
                b[r] -= f * b[i]
    return [b[i] / a[i][i] for i in range(p)]
