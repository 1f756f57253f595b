/* position.c -- the linear algebra of A = [Phi_q; e_in] and the position analysis
 * (Newton on the loop equations from the previous configuration).
 *
 * A square A (no redundant joints) is factored by a banded LU: the rows ordered by
 * the last body column they touch, so that a chain numbered along its length has a band
 * of a few bodies whatever its length -- per state the cost is linear in the bodies. A
 * linkage with redundant joints (more rows than columns) takes the dense complete
 * orthogonal decomposition (GSL COD): the minimum-norm least-squares solutions. */
#include "linkage_internal.h"

#include <gsl/gsl_blas.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* Newton's stop: every equation closed to this fraction of its scale (the length scale,
 * or 1 rad: 1e-14 relative); a residual that no longer falls (the rounding
 * floor of a long chain) is accepted below NEWTON_ACCEPT; anything else after
 * NEWTON_MAX_ITER is a failure. */
#define NEWTON_TOL 1e-14
#define NEWTON_ACCEPT 1e-11
#define NEWTON_MAX_ITER 40
/* A factorization whose smallest pivot is below this fraction of the largest is a
 * singular configuration (the input no longer determines the pose: an error of
 * eps / ratio ~ 1e-6 of the solution). */
#define SINGULAR_PIVOT_RATIO 1e-10
/* Rank decisions of the dense checks: singular values below this fraction of the largest. */
#define RANK_REL_TOL 1e-10

/* First and last column touched by a row in the solver's column order (body_pos; -1,
 * -1: the ground only). */
static void row_span(const lk_solver *s, const lk_row *r, int *lo, int *hi)
{
    *lo = -1;
    *hi = -1;
    for (int k = 0; k < 2; k++) {
        if (r->body[k] == SX_LINK_GROUND)
            continue;
        const int c0 = 3 * s->body_pos[r->body[k]];
        if (*lo < 0 || c0 < *lo)
            *lo = c0;
        if (c0 + 2 > *hi)
            *hi = c0 + 2;
    }
}

static const lk_solver *sort_solver; /* qsort's context (one solver set up at a time) */
static const lk_row *sort_rows;
static int row_compare(const void *a, const void *b)
{
    int ia = *(const int *)a, ib = *(const int *)b, alo, ahi, blo, bhi;
    row_span(sort_solver, &sort_rows[ia], &alo, &ahi);
    row_span(sort_solver, &sort_rows[ib], &blo, &bhi);
    if (ahi != bhi)
        return ahi < bhi ? -1 : 1;
    if (alo != blo)
        return alo < blo ? -1 : 1;
    return ia < ib ? -1 : (ia > ib);
}

/* The bodies' order for the band (reverse Cuthill-McKee on the graph of the bodies that a
 * row couples, computed once from the structure): body_pos[b] = b's position 0 .. nb - 1
 * (the ground -1). The numbering of a linkage file or of sx_linkage_from_case may put a
 * body coupled to the chain's start last (the scissor chain's slide block K0: a band of
 * the whole chain); this order gives the band of a few bodies whatever the numbering, so
 * that per state the cost is linear in the bodies. Each component from a
 * pseudo-peripheral body (the farthest of a breadth-first search from a body of least
 * degree), neighbours by increasing degree; ties by body index. */
static sx_status body_order(lk_model *M)
{
    lk_solver *s = &M->solver;
    const int nb = M->nb, nodes = nb + 1;
    int *deg = calloc((size_t)nodes + 1, sizeof *deg);
    int *start = calloc((size_t)nodes + 2, sizeof *start);
    int *adj = malloc((size_t)(2 * (M->m + 1) + 1) * sizeof *adj);
    int *level = malloc((size_t)nodes * sizeof *level);
    int *queue = malloc((size_t)nodes * sizeof *queue);
    int *seq = malloc((size_t)nodes * sizeof *seq);
    s->body_pos = malloc((size_t)nodes * sizeof *s->body_pos);
    sx_status st = SX_ERR_NOMEM;
    if (!deg || !start || !adj || !level || !queue || !seq || !s->body_pos)
        goto done;
    /* adjacency (compressed rows; duplicate edges kept: they only repeat a visit) */
    for (int k = 0; k <= M->m; k++) {
        const int b0 = M->rows[k].body[0], b1 = M->rows[k].body[1];
        if (b0 != SX_LINK_GROUND && b1 != SX_LINK_GROUND && b0 != b1)
            deg[b0]++, deg[b1]++;
    }
    for (int b = 0; b < nodes; b++)
        start[b + 1] = start[b] + deg[b];
    for (int b = 0; b < nodes; b++)
        level[b] = start[b]; /* fill cursor */
    for (int k = 0; k <= M->m; k++) {
        const int b0 = M->rows[k].body[0], b1 = M->rows[k].body[1];
        if (b0 != SX_LINK_GROUND && b1 != SX_LINK_GROUND && b0 != b1)
            adj[level[b0]++] = b1, adj[level[b1]++] = b0;
    }
    for (int b = 0; b < nodes; b++)
        s->body_pos[b] = -1;
    int placed = 0;
    while (placed < nb) {
        /* an unplaced body of least degree, then the farthest from it (twice) */
        int root = -1;
        for (int b = 1; b < nodes; b++)
            if (s->body_pos[b] < 0 && (root < 0 || deg[b] < deg[root]))
                root = b;
        for (int pass = 0; pass < 2; pass++) {
            for (int b = 0; b < nodes; b++)
                level[b] = -1;
            int head = 0, tail = 0, far = root;
            queue[tail++] = root;
            level[root] = 0;
            while (head < tail) {
                const int u = queue[head++];
                if (level[u] > level[far] || (level[u] == level[far] && deg[u] < deg[far]))
                    far = u;
                for (int e = start[u]; e < start[u + 1]; e++)
                    if (level[adj[e]] < 0 && s->body_pos[adj[e]] < 0)
                        level[adj[e]] = level[u] + 1, queue[tail++] = adj[e];
            }
            root = far;
        }
        /* Cuthill-McKee from root: neighbours by increasing degree */
        int head = placed, tail = placed;
        seq[tail++] = root;
        s->body_pos[root] = nb; /* visited mark (final positions below) */
        while (head < tail) {
            const int u = seq[head++];
            const int first = tail;
            for (int e = start[u]; e < start[u + 1]; e++) {
                const int v = adj[e];
                if (s->body_pos[v] < 0) {
                    s->body_pos[v] = nb;
                    seq[tail++] = v;
                }
            }
            for (int i = first + 1; i < tail; i++) { /* insertion sort by degree, index */
                const int v = seq[i];
                int j = i - 1;
                while (j >= first &&
                       (deg[seq[j]] > deg[v] || (deg[seq[j]] == deg[v] && seq[j] > v)))
                    seq[j + 1] = seq[j], j--;
                seq[j + 1] = v;
            }
        }
        placed = tail;
    }
    for (int k = 0; k < nb; k++) /* reversed */
        s->body_pos[seq[k]] = nb - 1 - k;
    s->body_pos[SX_LINK_GROUND] = -1;
    st = SX_OK;
done:
    free(deg);
    free(start);
    free(adj);
    free(level);
    free(queue);
    free(seq);
    return st;
}

static sx_status fill_setup(lk_model *M);

/* Allocate the solver for the structure of the current rows (once). */
static sx_status solver_setup(lk_model *M)
{
    lk_solver *s = &M->solver;
    if (s->rhs != NULL)
        return SX_OK;
    s->n = M->n;
    s->rows = M->m + 1;
    s->banded = s->rows == s->n;
    s->rhs = gsl_vector_alloc((size_t)s->rows);
    s->x = gsl_vector_alloc((size_t)s->n);
    s->res = gsl_vector_alloc((size_t)s->rows);
    s->rhs_t = gsl_vector_alloc((size_t)s->n);
    s->x_t = gsl_vector_alloc((size_t)s->rows);
    s->res_t = gsl_vector_alloc((size_t)s->n);
    if (!s->rhs || !s->x || !s->res || !s->rhs_t || !s->x_t || !s->res_t)
        return SX_ERR_NOMEM;
    if (s->banded) {
        s->order = malloc((size_t)s->rows * sizeof *s->order);
        if (!s->order)
            return SX_ERR_NOMEM;
        for (int k = 0; k < s->rows; k++)
            s->order[k] = k;
        sx_status st = body_order(M);
        if (st != SX_OK)
            return st;
        sort_solver = s;
        sort_rows = M->rows;
        qsort(s->order, (size_t)s->rows, sizeof *s->order, row_compare);
        s->lb = s->ub = 0;
        for (int k = 0; k < s->rows; k++) {
            int lo, hi;
            row_span(s, &M->rows[s->order[k]], &lo, &hi);
            if (lo >= 0 && k - lo > s->lb)
                s->lb = k - lo;
            if (hi >= 0 && hi - k > s->ub)
                s->ub = hi - k;
        }
        s->width = 2 * s->lb + s->ub + 1;
        for (int k = 0; k < s->rows; k++)
            if (s->order[k] == M->m)
                s->input_pos = k;
        s->lu = malloc((size_t)s->n * (size_t)s->width * sizeof *s->lu);
        s->ipiv = malloc((size_t)s->n * sizeof *s->ipiv);
        s->bx = malloc((size_t)s->n * sizeof *s->bx);
        s->row_end = malloc((size_t)s->n * sizeof *s->row_end);
        if (!s->lu || !s->ipiv || !s->bx || !s->row_end)
            return SX_ERR_NOMEM;
        st = fill_setup(M);
        if (st != SX_OK)
            return st;
    } else {
        s->dense = gsl_matrix_alloc((size_t)s->rows, (size_t)s->n);
        s->dense_t = gsl_matrix_alloc((size_t)s->n, (size_t)M->m);
        const size_t a = (size_t)(s->rows < s->n ? s->rows : s->n);
        const size_t at = (size_t)(M->m < s->n ? M->m : s->n);
        s->tau_q = gsl_vector_alloc(a);
        s->tau_z = gsl_vector_alloc(a);
        s->work = gsl_vector_alloc((size_t)s->n);
        s->perm = gsl_permutation_alloc((size_t)s->n);
        s->tau_q_t = gsl_vector_alloc(at > 0 ? at : 1);
        s->tau_z_t = gsl_vector_alloc(at > 0 ? at : 1);
        s->work_t = gsl_vector_alloc((size_t)(M->m > 0 ? M->m : 1));
        s->perm_t = gsl_permutation_alloc((size_t)(M->m > 0 ? M->m : 1));
        if (!s->dense || !s->dense_t || !s->tau_q || !s->tau_z || !s->work || !s->perm ||
            !s->tau_q_t || !s->tau_z_t || !s->work_t || !s->perm_t)
            return SX_ERR_NOMEM;
    }
    return SX_OK;
}

/* Row r's coefficients into a dense row of n (zeroed first). */
static void dense_row(const lk_row *r, double *out, int n)
{
    memset(out, 0, (size_t)n * sizeof *out);
    for (int k = 0; k < 2; k++) {
        if (r->body[k] == SX_LINK_GROUND)
            continue;
        const int c0 = 3 * (r->body[k] - 1);
        for (int e = 0; e < 3; e++)
            out[c0 + e] += r->c[k][e];
    }
}

/* The banded LU with partial pivoting (LAPACK's dgbtf2/dgbtrs written out for the narrow
 * bands of a linkage: GSL's band routines make BLAS calls per column, which cost more
 * than the arithmetic here). Row-wise storage: A(i, j) at lu[i width + j - i + lb],
 * j = i - lb .. i + lb + ub (the upper band widened by lb for the interchanges' fill-in). */
static double *band_at(const lk_solver *s, int i, int j)
{
    return &s->lu[(size_t)i * (size_t)s->width + (size_t)(j - i + s->lb)];
}

/* The band slots of the rows' coefficients, once (the structure is fixed): row position
 * k's structurally nonzero coefficients (lk_row_structure) are its fill_count[k] entries
 * fill_src (index 3 b + e into the row's c) -> fill_dst (index into lu) at 6 k; the
 * extents that the fill starts from (fill_end). And the pattern's storage. */
static sx_status fill_setup(lk_model *M)
{
    lk_solver *s = &M->solver;
    const size_t n = (size_t)s->n, w = (size_t)s->width;
    s->fill_src = malloc(n * 6 * sizeof *s->fill_src);
    s->fill_dst = malloc(n * 6 * sizeof *s->fill_dst);
    s->fill_count = malloc(n * sizeof *s->fill_count);
    s->fill_end = malloc(n * sizeof *s->fill_end);
    s->inv_pivot = malloc(n * sizeof *s->inv_pivot);
    s->col_map = malloc(n * sizeof *s->col_map);
    s->pattern = malloc(n * w);
    s->pattern_ipiv = malloc(n * sizeof *s->pattern_ipiv);
    s->l_start = malloc((n + 1) * sizeof *s->l_start);
    s->u_start = malloc((n + 1) * sizeof *s->u_start);
    s->urow_start = malloc((n + 1) * sizeof *s->urow_start);
    s->l_row = malloc(n * w * sizeof *s->l_row);
    s->l_off = malloc(n * w * sizeof *s->l_off);
    s->u_row = malloc(n * w * sizeof *s->u_row);
    s->u_off = malloc(n * w * sizeof *s->u_off);
    s->urow_k = malloc(n * w * sizeof *s->urow_k);
    s->piv_start = malloc((n + 1) * sizeof *s->piv_start);
    s->piv_row = malloc(n * w * sizeof *s->piv_row);
    s->zero_off = malloc(n * w * sizeof *s->zero_off);
    if (!s->piv_start || !s->piv_row || !s->zero_off)
        return SX_ERR_NOMEM;
    if (!s->fill_src || !s->fill_dst || !s->fill_count || !s->fill_end || !s->inv_pivot ||
        !s->col_map || !s->pattern || !s->pattern_ipiv || !s->l_start || !s->u_start ||
        !s->urow_start || !s->l_row || !s->l_off || !s->u_row || !s->u_off || !s->urow_k)
        return SX_ERR_NOMEM;
    s->pattern_valid = 0;
    for (int k = 0; k < s->rows; k++) {
        const int r = s->order[k];
        const lk_row *row = &M->rows[r];
        int nz[2][3], count = 0;
        lk_row_structure(M, r, nz);
        s->fill_end[k] = k; /* at least the diagonal */
        for (int b = 0; b < 2; b++) {
            if (row->body[b] == SX_LINK_GROUND)
                continue;
            const int c0 = 3 * s->body_pos[row->body[b]];
            for (int e = 0; e < 3; e++) {
                if (!nz[b][e])
                    continue;
                s->fill_src[6 * k + count] = 3 * b + e;
                s->fill_dst[6 * k + count] = (int)(band_at(s, k, c0 + e) - s->lu);
                count++;
            }
            if (c0 + 2 > s->fill_end[k])
                s->fill_end[k] = c0 + 2;
        }
        s->fill_count[k] = count;
    }
    for (int body = 1; body <= M->nb; body++)
        for (int e = 0; e < 3; e++)
            s->col_map[3 * (body - 1) + e] = 3 * s->body_pos[body] + e;
    return SX_OK;
}

/* A's rows (in row order) into the band storage: its structurally nonzero entries only
 * (every other entry of the band zero: after a factorization that kept the pattern's
 * interchanges only the pattern's entries are set back to zero, the rest are zeros
 * already). */
static void fill_band(lk_model *M)
{
    lk_solver *s = &M->solver;
    if (s->pattern_valid && s->lu_in_pattern) { /* only the pattern's entries can be nonzero */
        for (int e = 0; e < s->zero_count; e++)
            s->lu[s->zero_off[e]] = 0.0;
    } else {
        memset(s->lu, 0, (size_t)s->n * (size_t)s->width * sizeof *s->lu);
    }
    memcpy(s->row_end, s->fill_end, (size_t)s->rows * sizeof *s->row_end);
    for (int k = 0; k < s->rows; k++) {
        const double *c = &M->rows[s->order[k]].c[0][0];
        const int *src = s->fill_src + 6 * k, *dst = s->fill_dst + 6 * k;
        for (int e = 0; e < s->fill_count[k]; e++)
            s->lu[dst[e]] += c[src[e]];
    }
}

/* The structural pattern of the LU with the interchanges ipiv (the elimination of
 * band_lu on booleans, from the rows' structurally nonzero entries: a superset of the
 * numerically nonzero entries of every factorization with these interchanges), and from
 * it the index lists of the solves and of band_lu's updates: L's column j (rows l_row,
 * band indices l_off from l_start[j]), U's column j above the diagonal (u_row, u_off from
 * u_start[j]) and U's row j right of it (offsets urow_k from the diagonal, from
 * urow_start[j]); column j's rows below the diagonal before step j's interchange (the
 * pivot candidates: piv_row from piv_start[j]) and every entry of the pattern (zero_off).
 * Entries outside the pattern are zeros: skipping them changes no bit. */
static void band_pattern(lk_solver *s)
{
    const int n = s->n, lb = s->lb, width = s->width, up = width - 1 - lb;
    unsigned char *pat = s->pattern;
    memset(pat, 0, (size_t)n * (size_t)width);
    for (int k = 0; k < n; k++)
        for (int e = 0; e < s->fill_count[k]; e++)
            pat[s->fill_dst[6 * k + e]] = 1;
    int nl = 0, nr = 0, np = 0;
    for (int j = 0; j < n; j++) {
        const int p = s->ipiv[j], last_row = j + lb < n - 1 ? j + lb : n - 1;
        unsigned char *pj = pat + (size_t)j * (size_t)width + lb; /* column j of row j */
        s->piv_start[j] = np;
        for (int i = j + 1; i <= last_row; i++) /* column j below the diagonal, before the swap */
            if (pat[(size_t)i * (size_t)width + (size_t)(lb - (i - j))])
                s->piv_row[np++] = i;
        if (p != j) {
            unsigned char *pp = pat + (size_t)p * (size_t)width + lb - (p - j);
            for (int k = 0; k <= up; k++) {
                const unsigned char t = pj[k];
                pj[k] = pp[k];
                pp[k] = t;
            }
        }
        s->urow_start[j] = nr;
        for (int k = 1; k <= up && j + k < n; k++)
            if (pj[k])
                s->urow_k[nr++] = k;
        s->l_start[j] = nl;
        for (int i = j + 1; i <= last_row; i++) {
            unsigned char *pi = pat + (size_t)i * (size_t)width + lb - (i - j);
            if (!pi[0])
                continue;
            s->l_row[nl] = i;
            s->l_off[nl++] = (int)((size_t)i * (size_t)width + (size_t)(lb - (i - j)));
            for (int k = 1; k <= up; k++)
                pi[k] |= pj[k];
        }
    }
    s->l_start[n] = nl;
    s->urow_start[n] = nr;
    s->piv_start[n] = np;
    s->zero_count = 0;
    for (size_t k = 0; k < (size_t)n * (size_t)width; k++)
        if (pat[k])
            s->zero_off[s->zero_count++] = (int)k;
    int nu = 0;
    for (int j = 0; j < n; j++) { /* U's columns from its rows' patterns */
        s->u_start[j] = nu;
        for (int i = j - up > 0 ? j - up : 0; i < j; i++) {
            const size_t off = (size_t)i * (size_t)width + (size_t)(j - i + lb);
            if (pat[off]) {
                s->u_row[nu] = i;
                s->u_off[nu++] = (int)off;
            }
        }
    }
    s->u_start[n] = nu;
    memcpy(s->pattern_ipiv, s->ipiv, (size_t)n * sizeof *s->ipiv);
    s->pattern_valid = 1;
    s->patterns++;
}

/* Factor in place: L's multipliers below the diagonal, U on and above it, the reciprocals
 * of U's diagonal in inv_pivot (the solves multiply: no division on their critical path);
 * 0 on an exactly zero pivot. The pivot ratio min |U_jj| / max |U_jj| into s->pivot_ratio.
 * While the interchanges are those of the pattern (band_pattern), the pivot search runs
 * over column j's structurally nonzero entries (piv_row), the eliminations over L's
 * column j (l_row) and a row's update over the pivot row's pattern: every entry skipped
 * is an exact zero, so the bits are those of the full band loops. From the first other
 * interchange on, the band loops over the rows' extents (row_end, with the fill-in), and
 * the pattern is made anew for these interchanges at the end. */
static int band_lu(lk_solver *s)
{
    const int n = s->n, lb = s->lb, width = s->width;
    double lo = INFINITY, hi = 0.0;
    int same = s->pattern_valid; /* the interchanges so far are the pattern's */
    s->factorizations++;
    s->lu_in_pattern = 0;
    for (int j = 0; j < n; j++) {
        const int last_row = j + lb < n - 1 ? j + lb : n - 1;
        double *rj = band_at(s, j, j);
        int p = j;
        double big = fabs(rj[0]);
        if (same) {
            for (int e = s->piv_start[j]; e < s->piv_start[j + 1]; e++) {
                const int i = s->piv_row[e];
                const double a = fabs(rj[(size_t)(i - j) * (size_t)(width - 1)]);
                if (a > big)
                    big = a, p = i;
            }
        } else {
            for (int i = j + 1; i <= last_row; i++) {
                const double a = fabs(rj[(size_t)(i - j) * (size_t)(width - 1)]);
                if (a > big)
                    big = a, p = i;
            }
        }
        s->ipiv[j] = p;
        if (!(big > 0.0)) {
            s->pivot_ratio = 0.0;
            s->pattern_valid = 0;
            return 0;
        }
        same = same && s->pattern_ipiv[j] == p;
        if (p != j) {
            const int end = s->row_end[j] > s->row_end[p] ? s->row_end[j] : s->row_end[p];
            double *rp = band_at(s, p, j);
            for (int k = 0; k <= end - j; k++) {
                const double t = rj[k];
                rj[k] = rp[k];
                rp[k] = t;
            }
            const int t = s->row_end[j];
            s->row_end[j] = s->row_end[p];
            s->row_end[p] = t;
        }
        const int end = s->row_end[j];
        const double inv = 1.0 / rj[0];
        s->inv_pivot[j] = inv;
        if (big < lo) /* fmin, fmax: big is positive, not a NaN */
            lo = big;
        if (big > hi)
            hi = big;
        if (same) {
            const int *uk = s->urow_k + s->urow_start[j];
            const int nk = s->urow_start[j + 1] - s->urow_start[j];
            for (int e = s->l_start[j]; e < s->l_start[j + 1]; e++) {
                double *ri = s->lu + s->l_off[e]; /* band_at(s, l_row[e], j) */
                if (ri[0] == 0.0)
                    continue;
                const double l = ri[0] * inv;
                ri[0] = l;
                for (int k = 0; k < nk; k++)
                    ri[uk[k]] -= l * rj[uk[k]];
                const int i = s->l_row[e];
                if (end > s->row_end[i])
                    s->row_end[i] = end;
            }
            continue;
        }
        for (int i = j + 1; i <= last_row; i++) {
            double *ri = rj + (size_t)(i - j) * (size_t)(width - 1); /* band_at(s, i, j) */
            if (ri[0] == 0.0)
                continue;
            const double l = ri[0] * inv;
            ri[0] = l;
            for (int k = 1; k <= end - j; k++)
                ri[k] -= l * rj[k];
            if (end > s->row_end[i])
                s->row_end[i] = end;
        }
    }
    if (!same)
        band_pattern(s);
    else
        s->lu_in_pattern = 1; /* every nonzero within the pattern: fill_band's zeroing */
    s->pivot_ratio = hi > 0.0 ? lo / hi : 0.0;
    return 1;
}

/* x = A^-1 x (row order in, column order out), over the pattern's entries; x's entries
 * before row `first` zero and first <= the first nonzero's row - lb: L's columns before
 * it are skipped (their interchanges and updates only move and subtract zeros: the same
 * bits). U column by
 * column (x_j, then its column's updates of the rows above, which are independent of
 * each other): a dependency chain of one multiply and one update per row, not a row's
 * whole dot product. */
static void band_solve(const lk_solver *s, double *x, int first)
{
    const int n = s->n;
    const double *lu = s->lu;
    for (int j = first; j < n; j++) { /* L, the interchanges in their order */
        const int p = s->ipiv[j];
        if (p != j) {
            const double t = x[j];
            x[j] = x[p];
            x[p] = t;
        }
        const double xj = x[j];
        for (int e = s->l_start[j]; e < s->l_start[j + 1]; e++)
            x[s->l_row[e]] -= lu[s->l_off[e]] * xj;
    }
    for (int j = n - 1; j >= 0; j--) { /* U */
        const double xj = x[j] * s->inv_pivot[j];
        x[j] = xj;
        for (int e = s->u_start[j]; e < s->u_start[j + 1]; e++)
            x[s->u_row[e]] -= lu[s->u_off[e]] * xj;
    }
}

/* y = A^-T y (column order in, row order out), over the pattern's entries. */
static void band_solve_transposed(const lk_solver *s, double *y)
{
    const int n = s->n;
    const double *lu = s->lu;
    for (int j = 0; j < n; j++) { /* U^T */
        const double *rj = band_at(s, j, j);
        const double yj = y[j] * s->inv_pivot[j];
        y[j] = yj;
        for (int e = s->urow_start[j]; e < s->urow_start[j + 1]; e++)
            y[j + s->urow_k[e]] -= rj[s->urow_k[e]] * yj;
    }
    for (int j = n - 1; j >= 0; j--) { /* L^T, the interchanges in reverse */
        double sum = y[j];
        for (int e = s->l_start[j]; e < s->l_start[j + 1]; e++)
            sum -= lu[s->l_off[e]] * y[s->l_row[e]];
        y[j] = sum;
        const int p = s->ipiv[j];
        if (p != j) {
            const double t = y[j];
            y[j] = y[p];
            y[p] = t;
        }
    }
}

sx_status lk_factor(lk_model *M)
{
    sx_status st = solver_setup(M);
    if (st != SX_OK)
        return st;
    lk_solver *s = &M->solver;
    if (s->banded) {
        fill_band(M);
        s->factored = band_lu(s);
        if (!s->factored)
            return SX_ERR_SINGULAR;
        s->rank = (size_t)s->n; /* not known without a dense decomposition */
        return s->pivot_ratio > SINGULAR_PIVOT_RATIO ? SX_OK : SX_ERR_SINGULAR;
    }
    for (int k = 0; k < s->rows; k++)
        dense_row(&M->rows[k], gsl_matrix_ptr(s->dense, (size_t)k, 0), s->n);
    if (gsl_linalg_COD_decomp(s->dense, s->tau_q, s->tau_z, s->perm, &s->rank, s->work) !=
        GSL_SUCCESS)
        return SX_ERR_SINGULAR;
    return s->rank == (size_t)s->n ? SX_OK : SX_ERR_SINGULAR;
}

void lk_solve(lk_model *M, const double *b, double *x)
{
    lk_solver *s = &M->solver;
    if (s->banded) {
        for (int k = 0; k < s->rows; k++)
            s->bx[k] = b[s->order[k]];
        band_solve(s, s->bx, 0);
        for (int k = 0; k < s->n; k++) /* the solver's column order to q's */
            x[k] = s->bx[s->col_map[k]];
        return;
    } else {
        for (int k = 0; k < s->rows; k++)
            gsl_vector_set(s->rhs, (size_t)k, b[k]);
        gsl_linalg_COD_lssolve(s->dense, s->tau_q, s->tau_z, s->perm, s->rank, s->rhs, s->x,
                               s->res);
    }
    for (int k = 0; k < s->n; k++)
        x[k] = gsl_vector_get(s->x, (size_t)k);
}

void lk_solve_input(lk_model *M, double *x)
{
    lk_solver *s = &M->solver;
    if (!s->banded) {
        double *b = M->work;
        for (int k = 0; k <= M->m; k++)
            b[k] = k == M->m ? 1.0 : 0.0;
        lk_solve(M, b, x);
        return;
    }
    memset(s->bx, 0, (size_t)s->n * sizeof *s->bx);
    s->bx[s->input_pos] = 1.0;
    band_solve(s, s->bx, s->input_pos > s->lb ? s->input_pos - s->lb : 0);
    for (int k = 0; k < s->n; k++)
        x[k] = s->bx[s->col_map[k]];
}

sx_status lk_solve_transposed(lk_model *M, const double *b, double *y)
{
    sx_status st = solver_setup(M);
    if (st != SX_OK)
        return st;
    lk_solver *s = &M->solver;
    if (s->banded) {
        /* A^T y = b by the LU of A at the current rows: lk_state_eval's own when the rows
         * are still those it factored (one factorization per state), else a new one */
        if (!s->factored) {
            fill_band(M);
            s->factored = band_lu(s);
        }
        if (!s->factored || !(s->pivot_ratio > SINGULAR_PIVOT_RATIO))
            return SX_ERR_SINGULAR;
        for (int k = 0; k < s->n; k++) /* q's order to the solver's columns */
            s->bx[s->col_map[k]] = b[k];
        band_solve_transposed(s, s->bx);
        for (int k = 0; k < s->rows; k++)
            y[s->order[k]] = s->bx[k];
        s->rank_t = (size_t)M->m;
        return SX_OK;
    }
    /* redundant joints: Phi_q^T mu = b, minimum norm */
    for (int k = 0; k < s->n; k++)
        gsl_vector_set(s->rhs_t, (size_t)k, b[k]);
    double *row = malloc((size_t)s->n * sizeof *row);
    if (row == NULL)
        return SX_ERR_NOMEM;
    for (int k = 0; k < M->m; k++) {
        dense_row(&M->rows[k], row, s->n);
        for (int c = 0; c < s->n; c++)
            gsl_matrix_set(s->dense_t, (size_t)c, (size_t)k, row[c]);
    }
    free(row);
    gsl_vector_view xv = gsl_vector_subvector(s->x_t, 0, (size_t)M->m);
    if (M->m == 0 || gsl_linalg_COD_decomp(s->dense_t, s->tau_q_t, s->tau_z_t, s->perm_t,
                                           &s->rank_t, s->work_t) != GSL_SUCCESS)
        return SX_ERR_SINGULAR;
    gsl_linalg_COD_lssolve(s->dense_t, s->tau_q_t, s->tau_z_t, s->perm_t, s->rank_t, s->rhs_t,
                           &xv.vector, s->res_t);
    for (int k = 0; k < M->m; k++)
        y[k] = gsl_vector_get(s->x_t, (size_t)k);
    y[M->m] = gsl_blas_dnrm2(s->res_t);
    return SX_OK;
}

/* Numerical rank of a rows x cols matrix (copied) by its singular values; the ratio of
 * the smallest to the largest of them into *ratio. */
static int matrix_rank(const double *a, int rows, int cols, double *ratio)
{
    *ratio = 0.0;
    if (rows == 0 || cols == 0)
        return 0;
    const int tall = rows >= cols;
    const int r = tall ? rows : cols, c = tall ? cols : rows;
    gsl_matrix *U = gsl_matrix_alloc((size_t)r, (size_t)c);
    gsl_matrix *V = gsl_matrix_alloc((size_t)c, (size_t)c);
    gsl_vector *S = gsl_vector_alloc((size_t)c), *w = gsl_vector_alloc((size_t)c);
    int rank = -1;
    if (U && V && S && w) {
        for (int i = 0; i < rows; i++)
            for (int j = 0; j < cols; j++)
                gsl_matrix_set(U, (size_t)(tall ? i : j), (size_t)(tall ? j : i),
                               a[(size_t)i * (size_t)cols + (size_t)j]);
        if (gsl_linalg_SV_decomp(U, V, S, w) == GSL_SUCCESS) {
            const double top = gsl_vector_get(S, 0);
            rank = 0;
            for (int k = 0; k < c; k++)
                rank += gsl_vector_get(S, (size_t)k) > RANK_REL_TOL * top && top > 0.0;
            *ratio = top > 0.0 ? gsl_vector_get(S, (size_t)(c - 1)) / top : 0.0;
        }
    }
    gsl_matrix_free(U);
    gsl_matrix_free(V);
    gsl_vector_free(S);
    gsl_vector_free(w);
    return rank;
}

void lk_ranks(lk_model *M, int *rank_phi, int *rank_a)
{
    double *a = malloc(((size_t)M->m + 1) * (size_t)(M->n > 0 ? M->n : 1) * sizeof *a);
    *rank_phi = *rank_a = -1;
    if (a == NULL)
        return;
    for (int k = 0; k <= M->m; k++)
        dense_row(&M->rows[k], a + (size_t)k * (size_t)M->n, M->n);
    *rank_a = matrix_rank(a, M->m + 1, M->n, &M->condition);
    if (M->m + 1 == M->n && *rank_a == M->n) {
        /* A square and of full rank: Phi_q (A without its last row) has full row rank m by
         * the same test, no second decomposition: the singular values interlace,
         * sigma_m(Phi_q) >= sigma_n(A) > RANK_REL_TOL sigma_1(A) >= RANK_REL_TOL
         * sigma_1(Phi_q) */
        *rank_phi = M->m;
    } else {
        double unused;
        *rank_phi = matrix_rank(a, M->m, M->n, &unused);
    }
    free(a);
}

/* A row's residual in its scale: angle rows in rad, the others in the length scale. */
static double row_residual(const lk_model *M, int r)
{
    const lk_row *row = &M->rows[r];
    int angular = 1; /* rows with only phi coefficients */
    for (int b = 0; b < 2; b++)
        angular = angular && row->c[b][0] == 0.0 && row->c[b][1] == 0.0;
    return fabs(row->value) / (angular ? 1.0 : M->length_scale);
}

sx_status lk_position(lk_model *M, double *q, double s, int *iterations, int *worst_row)
{
    const int n = M->n;
    double *b = M->work; /* [m + 1] and dq [n] */
    double *dq = b + M->m + 1;
    sx_status st = SX_ERR_NUMERIC;
    double previous = INFINITY;
    int it = 0;
    for (;; it++) {
        lk_rows_eval(M, q, NULL, s);
        double worst = 0.0;
        *worst_row = 0;
        for (int k = 0; k <= M->m; k++) {
            const double r = row_residual(M, k);
            if (r > worst || !isfinite(r)) {
                worst = isfinite(r) ? r : INFINITY;
                *worst_row = k;
            }
        }
        if (worst <= NEWTON_TOL && (it > 0 || !M->newton_polish || worst == 0.0)) {
            /* closed to 1e-14 of the scale (polish: after a step at least) */
            st = SX_OK;
            break;
        }
        if (worst <= NEWTON_ACCEPT && worst > 0.5 * previous) {
            st = SX_OK; /* the rounding floor of a long chain: no more progress */
            break;
        }
        if (it == NEWTON_MAX_ITER || !isfinite(worst))
            break;
        previous = worst;
        sx_status fs = lk_factor(M);
        if (fs != SX_OK) {
            st = fs;
            break;
        }
        for (int k = 0; k <= M->m; k++)
            b[k] = -M->rows[k].value;
        lk_solve(M, b, dq);
        for (int k = 0; k < n; k++)
            q[k] += dq[k];
    }
    *iterations = it;
    return st;
}
