/* provenance.h -- what made a sweep's records: the scissor-xval commit, the compiler,
 * the versions of the libraries this process has loaded, the CPU and the host. Every
 * result line carries it ("provenance"), merge groups the cases by it (sweep.md's
 * header, provenance.csv) and warns where shards differ: MuJoCo's results are known
 * to change between versions and between CPUs with and without AVX-512. */
#ifndef SX_SWEEP_PROVENANCE_H
#define SX_SWEEP_PROVENANCE_H

#include <stddef.h>

/* The fields, in the order of the JSON object and of provenance.csv's columns. */
#define SX_PROVENANCE_FIELDS(X)                                                      \
    X(commit)   /* git describe --always --dirty at build time, or "unknown" */      \
    X(compiler) /* the compiler of the sweep code (__VERSION__) */                   \
    X(ode)      /* versions of the libraries loaded in this process, "not linked" */ \
    X(simbody)                                                                       \
    X(mujoco)                                                                        \
    X(gsl)                                                                           \
    X(libccd)                                                                        \
    X(cpu)       /* /proc/cpuinfo's model name */                                    \
    X(cpu_flags) /* its vector extensions among sse4_2 avx fma avx2 avx512f */       \
    X(host)      /* gethostname */

typedef struct sx_provenance {
#define SX_PROVENANCE_MEMBER(name) char name[256];
    SX_PROVENANCE_FIELDS(SX_PROVENANCE_MEMBER)
#undef SX_PROVENANCE_MEMBER
} sx_provenance;

/* The field names, in order, and their count. */
extern const char *const sx_provenance_names[];
extern const int sx_provenance_count;

/* Field k of p (sizeof p->commit bytes); the slot to write it. */
const char *sx_provenance_field(const sx_provenance *p, int k);
char *sx_provenance_slot(sx_provenance *p, int k);

/* This process's provenance (computed once, then cached). */
const sx_provenance *sx_provenance_get(void);

#endif
