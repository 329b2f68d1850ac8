"""The C helpers every generated run includes: ``sgn``, ``sat`` and a vectorisable ``sincos``.

``sc(x, &s, &c)`` is fdlibm's (musl's) ``__sin`` and ``__cos`` kernels after a three-part
Cody-Waite reduction by pi/2 (exact for ``|x| < 2^20 pi/2``), written without branches or
calls (the quadrant picks by selects) so that gcc vectorises a loop of them across the members
of a batch at ``-O2``. Its results are within one ulp of glibc's ``sin`` and ``cos`` (they
agree bit for bit on most arguments) and, being plain IEEE arithmetic without contraction, the
same on every CPU and every vector width. Past ``TRIG_LIMIT`` (or a non-finite angle) the
generated code takes libm's ``sin`` and ``cos`` instead.
"""

HELPERS = r"""
#ifndef INLINE
#define INLINE inline
#endif
#define TRIG_LIMIT 1.0e6
static inline double sgn(double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : x); }
static inline double sat(double x) { return x < -1.0 ? -1.0 : (x > 1.0 ? 1.0 : x); }
static INLINE void sc(double x, double *sn, double *cs)
{
    const double toint = 6755399441055744.0; /* 1.5 * 2^52: adding it rounds to an integer */
    const double pio2_1 = 1.57079632673412561417e+00, pio2_2 = 6.07710050630396597660e-11,
                 pio2_3 = 2.02226624871116645580e-21, pio2_3t = 8.47842766036889956997e-32;
    double fn = (x * 6.36619772367581382433e-01 + toint) - toint; /* rint(x / (pi/2)) */
    double t = x - fn * pio2_1; /* exact: 33-bit parts */
    double w = fn * pio2_2;
    double r = t - w;
    t = r;
    w = fn * pio2_3;
    r = t - w;
    w = fn * pio2_3t - ((t - r) - w);
    double y0 = r - w, y1 = (r - y0) - w; /* x - fn pi/2 = y0 + y1 */
    double z = y0 * y0, zz = z * z, v = z * y0;
    double rs = 8.33333333332248946124e-03
                + z * (-1.98412698298579493134e-04 + z * 2.75573137070700676789e-06)
                + z * zz * (-2.50507602534068634195e-08 + z * 1.58969099521155010221e-10);
    double s = y0 - ((z * (0.5 * y1 - v * rs) - y1) - v * -1.66666666666666324348e-01);
    double rc = z * (4.16666666666666019037e-02
                     + z * (-1.38888888888741095749e-03 + z * 2.48015872894767294178e-05))
                + zz * zz * (-2.75573143513906633035e-07
                             + z * (2.08757232129817482790e-09 + z * -1.13596475577881948265e-11));
    double hz = 0.5 * z, one = 1.0 - hz;
    double c = one + (((1.0 - one) - hz) + (z * rc - y0 * y1));
    double rem = fn - 4.0 * ((fn * 0.25 + toint) - toint); /* fn mod 4, in -2 .. 2 */
    double odd = fabs(rem);
    double s1 = odd == 1.0 ? c : s, c1 = odd == 1.0 ? s : c;
    *sn = (rem > 1.5 || rem < -0.5) ? -s1 : s1;
    *cs = (rem > 0.5 || rem < -1.5) ? -c1 : c1;
}
"""
