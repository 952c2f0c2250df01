/*
 * groundeffect_sums.h - the panel sums of groundeffect_channel_eval, four
 * panels a step.  Not a header of its own: groundeffect.c includes it once
 * for the build's own target and, on x86, once more for AVX, and picks
 * one at run time (the wing's channel sum is half the time of a vehicle
 * equilibrium, and AVX does four panels an instruction where SSE2 does
 * two).  Both copies are the same source, lane by lane the same IEEE
 * operations in the same order (no FMA: neither target has it, and ISO C
 * mode does not contract), so they give the same bits;
 * test_aero_groundeffect holds them to it.
 *
 * Before including: GAPS_NAME, SUMS_NAME and STEEP_NAME (the functions' names),
 * SUMS_ATTR (their target attribute, or nothing), SUMS_W (lanes: 2 for
 * SSE2, 4 for AVX), SUMS_VEC and SUMS_VECL (vectors of SUMS_W doubles and
 * of as many 64-bit integers, for comparisons), SUMS_LANES (a comparison's
 * lanes as bits) and SUMS_MIN (a < b ? a : b by lanes); it undefines them
 * at the end.  The series are groundeffect.c's KERNEL_SERIES5 and 9.  The baseline copy is two
 * wide because wider vectors lowered to SSE2 cost three times as much.
 * Either way four panels make a step, kept in four partial sums, so the
 * two copies add the same terms in the same order.
 *
 * The gap polyline g is padded by groundeffect_gap_prepare: its points
 * n .. n + GROUNDEFFECT_PAD - 1 repeat the leading edge, so a padding
 * panel has dx = 0 and adds exactly 0 to every sum (g->dx: the widths,
 * the sums' subtraction done once).
 * np4 is the number of points worked on, a multiple of 4 beyond the last
 * panel's end point
 * (channel_eval).  GAPS_NAME fills h (np4 points) with the gap at
 * clearance hbar and returns the least.  SUMS_NAME adds shift to h (0, or
 * what raises the least gap to the floor: adding 0 to a gap above the
 * floor leaves it exact), fills the reciprocals
 * ih = 1/h and ratios rat = h(0)/h and returns sums[0..2] = the lift sum,
 * the moment sum and (when deriv) the height derivative's sum.  Each sum
 * is kept as four partial sums (panels 0, 4, 8 ... in the first, and so
 * on), added at the end: sequential adding is one long chain of additions
 * and was the loop's bottleneck.  The series for the moment kernel takes
 * five terms for a pair of panels (0-1, 2-3, ...) whose z^2 are both
 * below 1e-4 and nine otherwise.
 */
SUMS_ATTR static double
GAPS_NAME(const struct groundeffect_gap *g, double hbar, double sn, double ic, int np4,
    double *h)
{
	/* two running minima: one alone is a chain of dependent selects */
	SUMS_VEC mn0, mn1, xf, e, hv;
	double lo;
	int i, l;

	for (l = 0; l < SUMS_W; l++)
		/* cppcheck-suppress uninitvar ; a lane store sets it, cppcheck takes a use */
		mn0[l] = mn1[l] = INFINITY;
	for (i = 0; i < np4; i += SUMS_W) {
		memcpy(&xf, g->xf + i, sizeof xf);
		memcpy(&e, g->e + i, sizeof e);
		hv = hbar + xf * sn - e * ic;
		memcpy(h + i, &hv, sizeof hv);
		mn0 = SUMS_MIN(hv, mn0);
		if ((i += SUMS_W) >= np4)
			break;
		memcpy(&xf, g->xf + i, sizeof xf);
		memcpy(&e, g->e + i, sizeof e);
		hv = hbar + xf * sn - e * ic;
		memcpy(h + i, &hv, sizeof hv);
		mn1 = SUMS_MIN(hv, mn1);
	}
	/* the gaps are finite (check_args): plain compares, not fmin() calls */
	lo = mn0[0];
	for (l = 0; l < SUMS_W; l++) {
		if (mn0[l] < lo)
			lo = mn0[l];
		if (mn1[l] < lo)
			lo = mn1[l];
	}
	return lo;
}

/*
 * panels_steep on a step's moment terms, taken and given back by value:
 * with tm's address taken in the loop, the compiler kept it in memory at
 * every step, the steep ones or not.
 */
SUMS_ATTR static SUMS_VEC __attribute__((noinline))
STEEP_NAME(const struct groundeffect_gap *g, const double *h, const double *ih,
    const double *rat, int j, SUMS_VEC tm)
{
	double t[SUMS_W];

	memcpy(t, &tm, sizeof t);
	panels_steep(g, h, ih, rat, j, SUMS_W, t);
	memcpy(&tm, t, sizeof tm);
	return tm;
}

SUMS_ATTR static void
SUMS_NAME(const struct groundeffect_gap *g, double shift, double *h, double *ih, double *rat,
    int np4, int deriv, double *sums)
{
	const int n = g->n, m = n - 1;
	const double h0 = h[0] + shift;
	SUMS_VEC acc_l[4 / SUMS_W], acc_m[4 / SUMS_W], acc_d[4 / SUMS_W], zero;
	double part[3][4], ih2;
	int i, k, l;

	/*
	 * The accumulators are set and read whole (memcpy), never by lane: a
	 * lane access made the compiler keep them in memory, a store each at
	 * every step.
	 */
	for (l = 0; l < SUMS_W; l++)
		/* cppcheck-suppress uninitvar ; a lane store sets it, cppcheck takes a use */
		zero[l] = 0.0;
	for (k = 0; k < 4 / SUMS_W; k++)
		acc_l[k] = acc_m[k] = acc_d[k] = zero;
	/*
	 * shift 0 (the least gap at or above the floor: every gap positive)
	 * leaves h as it is, h + 0 being h to the bit: not stored again.
	 */
	if (shift == 0.0)
		for (i = 0; i < np4; i += SUMS_W) {
			SUMS_VEC hv, r;

			memcpy(&hv, h + i, sizeof hv);
			r = 1.0 / hv;
			memcpy(ih + i, &r, sizeof r);
			r = h0 * r;
			memcpy(rat + i, &r, sizeof r);
		}
	else
		for (i = 0; i < np4; i += SUMS_W) {
			SUMS_VEC hv, r;

			memcpy(&hv, h + i, sizeof hv);
			hv = hv + shift;
			memcpy(h + i, &hv, sizeof hv);
			r = 1.0 / hv;
			memcpy(ih + i, &r, sizeof r);
			r = h0 * r;
			memcpy(rat + i, &r, sizeof r);
		}
	rat[0] = 1.0;		/* h(0)/h(0), exactly */
	ih2 = 2.0 * ih[0];
	for (i = 0; i < m; i += 4)
		for (k = 0; k < 4 / SUMS_W; k++) {
			const int j = i + k * SUMS_W;
			SUMS_VEC ha, hb, iha, ihb, iha_raw, ihb_raw, xa, dx, r, q, z, z2, p, kk, tl, tm;
			int lt, few, all, big, pr;

			memcpy(&ha, h + j, sizeof ha);
			memcpy(&hb, h + j + 1, sizeof hb);
			memcpy(&iha, rat + j, sizeof iha);
			memcpy(&ihb, rat + j + 1, sizeof ihb);
			memcpy(&iha_raw, ih + j, sizeof iha_raw);
			memcpy(&ihb_raw, ih + j + 1, sizeof ihb_raw);
			memcpy(&xa, g->xf + j, sizeof xa);
			memcpy(&dx, g->dx + j, sizeof dx);
			r = hb * iha_raw - 1.0;
			q = ha / (ha + hb);
			z = r * q;
			z2 = z * z;
			/*
			 * lt: the lanes whose z^2 is below 1e-4; few: bit 2 pr set
			 * where both z^2 of pair pr are.  Every pair is so (all)
			 * exactly when every lane is, so the common step tests lt
			 * alone and forms few only when some lane is not.
			 * |r| >= 0.5 (rare: a steep gap close to the water)
			 * takes the log form below; it needs z^2 >= 0.04 (z = r /
			 * (2 + r)), so big (some z^2 not below 0.039) flags the step.
			 * A NaN fails both compares, as it did lane by lane.
			 */
			lt = SUMS_LANES(z2 < 1e-4);
			all = lt == (1 << SUMS_W) - 1;
			big = SUMS_LANES(z2 < 0.039) != (1 << SUMS_W) - 1;
			if (all) {
				p = KERNEL_SERIES5(z2);
			} else {
				few = lt & lt >> 1 & 0x5 & ((1 << SUMS_W) - 1);
				p = KERNEL_SERIES9(z2);
				if (few != 0) {
					SUMS_VEC p5 = KERNEL_SERIES5(z2);
					SUMS_VECL fm = { 0 };

					for (pr = 0; pr < SUMS_W; pr++)
						fm[pr] = few >> (pr & ~1) & 1 ? -1 : 0;
					p = (SUMS_VEC)(((SUMS_VECL)p5 & fm) | ((SUMS_VECL)p & ~fm));
				}
			}
			/*
			 * (z + z) q q p is 2 r q q q p to the bit: (2 r) q rounds
			 * to twice the rounded r q, doubling being exact.
			 */
			kk = ha * ihb_raw * q + (z + z) * q * q * p;
			tl = dx * iha * ihb;
			tm = dx * ((xa - 0.75) * iha * ihb + dx * kk * iha * iha);
			if (big)
				tm = STEEP_NAME(g, h, ih, rat, j, tm);
			acc_l[k] += tl;
			acc_m[k] += tm;
		}
	if (deriv)
		for (i = 0; i < m; i += 4)
			for (k = 0; k < 4 / SUMS_W; k++) {
				const int j = i + k * SUMS_W;
				SUMS_VEC dx, ra, rb, ia, ib;

				memcpy(&dx, g->dx + j, sizeof dx);
				memcpy(&ra, rat + j, sizeof ra);
				memcpy(&rb, rat + j + 1, sizeof rb);
				memcpy(&ia, ih + j, sizeof ia);
				memcpy(&ib, ih + j + 1, sizeof ib);
				acc_d[k] += dx * ra * rb * (ih2 - ia - ib);
			}
	for (k = 0; k < 4 / SUMS_W; k++) {
		memcpy(part[0] + k * SUMS_W, &acc_l[k], sizeof acc_l[k]);
		memcpy(part[1] + k * SUMS_W, &acc_m[k], sizeof acc_m[k]);
		memcpy(part[2] + k * SUMS_W, &acc_d[k], sizeof acc_d[k]);
	}
	for (k = 0; k < 3; k++)
		sums[k] = (part[k][0] + part[k][1]) + (part[k][2] + part[k][3]);
}

#undef GAPS_NAME
#undef SUMS_NAME
#undef STEEP_NAME
#undef SUMS_ATTR
#undef SUMS_W
#undef SUMS_VEC
#undef SUMS_VECL
#undef SUMS_LANES
#undef SUMS_MIN
