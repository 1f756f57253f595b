/* provenance.c -- the build and the machine behind a sweep's records.
 *
 * A library counts as linked when this process has it loaded (dl_iterate_phdr): the
 * front end `scissor-xval` has ODE, GSL and libccd but not Simbody or MuJoCo (it execs
 * scissor-xval-engines for those commands), so its records say "not linked" for them.
 * The versions are the libraries' own run-time answers where they have one, looked up
 * with dlsym so that sweep/ links none of the engines: mj_versionString(),
 * SimTK_version_simbody(), gsl_version, dGetConfiguration() (ODE's build options; ODE
 * has no run-time version, so its pkg-config version at build time is given with the
 * loaded file's name). libccd has no run-time query at all: pkg-config's at build. */
#define _GNU_SOURCE /* RTLD_DEFAULT, dl_iterate_phdr */
#include "provenance.h"

#include "sx_build_info.h" /* SX_GIT_DESCRIBE, generated at build time */

#include <dlfcn.h>
#include <gsl/gsl_version.h>
#include <link.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef SX_ODE_PKG_VERSION
#define SX_ODE_PKG_VERSION "unknown"
#endif
#ifndef SX_CCD_PKG_VERSION
#define SX_CCD_PKG_VERSION "unknown"
#endif

#define SX_PROVENANCE_NAME(name) #name,
const char *const sx_provenance_names[] = {SX_PROVENANCE_FIELDS(SX_PROVENANCE_NAME)};
#undef SX_PROVENANCE_NAME
const int sx_provenance_count = (int)(sizeof sx_provenance_names / sizeof sx_provenance_names[0]);

char *sx_provenance_slot(sx_provenance *p, int k)
{
    char *fields[] = {
#define SX_PROVENANCE_REF(name) p->name,
        SX_PROVENANCE_FIELDS(SX_PROVENANCE_REF)
#undef SX_PROVENANCE_REF
    };
    return k >= 0 && k < sx_provenance_count ? fields[k] : NULL;
}

const char *sx_provenance_field(const sx_provenance *p, int k)
{
    const char *fields[] = {
#define SX_PROVENANCE_REF(name) p->name,
        SX_PROVENANCE_FIELDS(SX_PROVENANCE_REF)
#undef SX_PROVENANCE_REF
    };
    return k >= 0 && k < sx_provenance_count ? fields[k] : "";
}

/* The file name of the loaded shared object whose name starts with prefix. */
typedef struct loaded_lookup {
    const char *prefix;
    char file[64];
} loaded_lookup;

static int find_loaded(struct dl_phdr_info *info, size_t size, void *user)
{
    (void)size;
    loaded_lookup *l = user;
    if (info->dlpi_name == NULL || info->dlpi_name[0] == '\0') {
        return 0;
    }
    const char *base = strrchr(info->dlpi_name, '/');
    base = base ? base + 1 : info->dlpi_name;
    if (strncmp(base, l->prefix, strlen(l->prefix)) != 0) {
        return 0;
    }
    /* the real file: libode.so.8 -> libode.so.8.0.2 */
    char *real = realpath(info->dlpi_name, NULL);
    const char *name = real ? strrchr(real, '/') : NULL;
    snprintf(l->file, sizeof l->file, "%s", name ? name + 1 : base);
    free(real);
    return 1;
}

/* 1 and the loaded file's name when a library named prefix* is loaded. */
static int loaded(const char *prefix, char *file, size_t len)
{
    loaded_lookup l = {prefix, ""};
    if (!dl_iterate_phdr(find_loaded, &l)) {
        return 0;
    }
    snprintf(file, len, "%s", l.file);
    return 1;
}

/* A function of a loaded library by name (memcpy: ISO C has no cast from an object
 * pointer to a function pointer), NULL if none has it. */
typedef const char *(*text_fn)(void);
typedef void (*version_fn)(int *, int *, int *);

static text_fn text_function(const char *name)
{
    void *sym = dlsym(RTLD_DEFAULT, name);
    text_fn fn = NULL;
    if (sym != NULL) {
        memcpy(&fn, &sym, sizeof fn);
    }
    return fn;
}

static version_fn version_function(const char *name)
{
    void *sym = dlsym(RTLD_DEFAULT, name);
    version_fn fn = NULL;
    if (sym != NULL) {
        memcpy(&fn, &sym, sizeof fn);
    }
    return fn;
}

static void library_versions(sx_provenance *p)
{
    char file[64];
    /* ODE */
    if (loaded("libode.so", file, sizeof file)) {
        text_fn config = text_function("dGetConfiguration");
        const char *cfg = config ? config() : NULL;
        const char *precision = cfg == NULL                           ? ""
                                : strstr(cfg, "ODE_double_precision") ? ", double precision"
                                : strstr(cfg, "ODE_single_precision") ? ", single precision"
                                                                      : "";
        snprintf(p->ode, sizeof p->ode, "%s (pkg-config at build; %s loaded%s)", SX_ODE_PKG_VERSION,
                 file, precision);
    } else {
        snprintf(p->ode, sizeof p->ode, "not linked");
    }
    /* Simbody */
    version_fn simbody = version_function("SimTK_version_simbody");
    if (simbody != NULL) {
        int major = 0, minor = 0, build = 0;
        simbody(&major, &minor, &build);
        snprintf(p->simbody, sizeof p->simbody, "%d.%d.%d", major, minor, build);
    } else {
        snprintf(p->simbody, sizeof p->simbody, "not linked");
    }
    /* MuJoCo */
    text_fn mujoco = text_function("mj_versionString");
    snprintf(p->mujoco, sizeof p->mujoco, "%s", mujoco ? mujoco() : "not linked");
    /* GSL: sweep/ links it (the random mode's generator) */
    snprintf(p->gsl, sizeof p->gsl, "%s", gsl_version);
    /* libccd */
    if (loaded("libccd.so", file, sizeof file)) {
        snprintf(p->libccd, sizeof p->libccd,
                 "%s (pkg-config at build, no run-time query; %s loaded)", SX_CCD_PKG_VERSION,
                 file);
    } else {
        snprintf(p->libccd, sizeof p->libccd, "not linked");
    }
}

/* The first processor's model name and which of the vector extensions the results may
 * depend on it has (MuJoCo's AVX paths). */
static void cpu_figures(sx_provenance *p)
{
    snprintf(p->cpu, sizeof p->cpu, "unknown");
    snprintf(p->cpu_flags, sizeof p->cpu_flags, "unknown");
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (f == NULL) {
        return;
    }
    char line[8192];
    int have_model = 0, have_flags = 0;
    while ((!have_model || !have_flags) && fgets(line, sizeof line, f) != NULL) {
        char *colon = strchr(line, ':');
        if (colon == NULL) {
            continue;
        }
        char *value = colon + 1 + (colon[1] == ' ');
        value[strcspn(value, "\n")] = '\0';
        if (!have_model && strncmp(line, "model name", 10) == 0) {
            snprintf(p->cpu, sizeof p->cpu, "%s", value);
            have_model = 1;
        } else if (!have_flags && strncmp(line, "flags", 5) == 0) {
            static const char *const wanted[] = {"sse4_2", "avx", "fma", "avx2", "avx512f"};
            size_t n = 0;
            p->cpu_flags[0] = '\0';
            for (size_t k = 0; k < sizeof wanted / sizeof wanted[0]; k++) {
                /* a whole word of the list */
                size_t len = strlen(wanted[k]);
                for (const char *s = strstr(value, wanted[k]); s; s = strstr(s + 1, wanted[k])) {
                    if ((s == value || s[-1] == ' ') && (s[len] == ' ' || s[len] == '\0')) {
                        n += (size_t)snprintf(p->cpu_flags + n, sizeof p->cpu_flags - n, "%s%s",
                                              n ? " " : "", wanted[k]);
                        break;
                    }
                }
            }
            if (n == 0) {
                snprintf(p->cpu_flags, sizeof p->cpu_flags, "none");
            }
            have_flags = 1;
        }
    }
    fclose(f);
}

const sx_provenance *sx_provenance_get(void)
{
    static sx_provenance p;
    static int done;
    if (done) {
        return &p;
    }
    snprintf(p.commit, sizeof p.commit, "%s", SX_GIT_DESCRIBE);
#if defined(__clang__)
    snprintf(p.compiler, sizeof p.compiler, "%s", __VERSION__); /* "Debian Clang 14.0.6" */
#elif defined(__GNUC__)
    snprintf(p.compiler, sizeof p.compiler, "gcc %s", __VERSION__); /* "12.2.0" */
#else
    snprintf(p.compiler, sizeof p.compiler, "unknown");
#endif
    library_versions(&p);
    cpu_figures(&p);
    if (gethostname(p.host, sizeof p.host) != 0) {
        snprintf(p.host, sizeof p.host, "unknown");
    }
    p.host[sizeof p.host - 1] = '\0';
    done = 1;
    return &p;
}
