/* simbody_internal.h -- private to simbody/: what a scissor case's run (run.cc) asks of the
 * linkage model (linkage_run.cc) beyond sx_simbody_linkage_run. */
#ifndef SX_SIMBODY_INTERNAL_H
#define SX_SIMBODY_INTERNAL_H

#include "simbodysim.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sx_simbody_case_run {
    /* the input's generalized force Q is left NaN: the scissor files do not carry it, and
     * it costs a calcG and a null vector per row (0.55G of the paper run's 12.7G
     * instructions) */
    int skip_input_force;
    /* non-NULL: every row's T, V and W into it too (sx_energy_ledger_balance), for the
     * case's energy residual (sx_energy_ledger_residual: the case's load scale) */
    sx_energy_ledger *ledger;
} sx_simbody_case_run;

/* sx_simbody_linkage_run with a case's requests (NULL: none, sx_simbody_linkage_run). */
sx_status sx_simbody_linkage_run_case(const sx_linkage *L, const sx_simbody_options *opt,
                                      const sx_simbody_case_run *cr, sx_linkage_result **out,
                                      sx_simbody_linkage_stats *stats, char *err, size_t errlen);

/* "Simbody MAJOR.MINOR.BUILD" of the library linked, into a stats struct's version. */
void sx_simbody_version(char *buf, size_t n);

#ifdef __cplusplus
}

#include <cstdio>
#include <exception>
#include <new>

/* An entry point's Simbody calls, run(), inside one guard: every exception is one line in
 * err, out of memory SX_ERR_NOMEM, any other SX_ERR_SOLVER with its text. */
template <class Run> sx_status sx_simbody_guarded(Run run, char *err, size_t errlen)
{
    try {
        return run();
    } catch (const std::bad_alloc &) {
        std::snprintf(err, errlen, "simbody: out of memory");
        return SX_ERR_NOMEM;
    } catch (const std::exception &e) {
        std::snprintf(err, errlen, "simbody: %s", e.what());
        return SX_ERR_SOLVER;
    }
}
#endif

#endif /* SX_SIMBODY_INTERNAL_H */
