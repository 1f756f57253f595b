/* test_topology.c -- the names and indices of mechanism/: the joint-index helpers
 * against the joint names and members of docs/model.md (spelled out here), the column
 * and file-name tables against CSV headers written out by hand, a result written and
 * read back bit for bit, the peak joint force against a direct search, the integrator
 * names and the status table. */
#include "mechanism.h"
#include "sx_test.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static void check_joints(int n)
{
    sx_topology *topo = sx_topology_create(n);
    int *seen = calloc((size_t)topo->joint_count, sizeof *seen);
    char want[SX_NAMELEN];
    for (int t = 1; t <= n; t++) {
        int j = sx_joint_pivot(n, t);
        seen[j]++;
        snprintf(want, sizeof want, "k_%d", t);
        sx_test_true(strcmp(topo->joints[j].name, want) == 0, "N = %d: joint %d is %s", n, j, want);
        sx_test_true(topo->joints[j].first == sx_pole_index(t, SX_POLE_A) &&
                         topo->joints[j].second == sx_pole_index(t, SX_POLE_B),
                     "N = %d: %s on a_%d by b_%d", n, want, t, t);
    }
    for (int t = 1; t < n; t++) {
        int j = sx_joint_top(n, t);
        seen[j]++;
        snprintf(want, sizeof want, "i_%d2", t);
        sx_test_true(strcmp(topo->joints[j].name, want) == 0, "N = %d: joint %d is %s", n, j, want);
        sx_test_true(topo->joints[j].first == sx_pole_index(t, SX_POLE_A),
                     "N = %d: %s on a_%d", n, want, t);
        sx_test_true(topo->joints[j].second == sx_pole_index(t + 1, SX_POLE_B),
                     "N = %d: %s by b_%d", n, want, t + 1);
        j = sx_joint_bottom(n, t);
        seen[j]++;
        snprintf(want, sizeof want, "j_%d2", t);
        sx_test_true(strcmp(topo->joints[j].name, want) == 0, "N = %d: joint %d is %s", n, j, want);
        sx_test_true(topo->joints[j].first == sx_pole_index(t, SX_POLE_B) &&
                         topo->joints[j].second == sx_pole_index(t + 1, SX_POLE_A),
                     "N = %d: %s on b_%d by a_%d", n, want, t, t + 1);
    }
    int j = sx_joint_slider(n);
    seen[j]++;
    sx_test_true(strcmp(topo->joints[j].name, "i_11") == 0 &&
                     topo->joints[j].second == SX_MEMBER_SLIDER &&
                     strcmp(topo->poles[topo->joints[j].first].name, "b_1") == 0,
                 "N = %d: i_11 on b_1 by K0", n);
    j = sx_joint_ground(n);
    seen[j]++;
    sx_test_true(strcmp(topo->joints[j].name, "j_11") == 0 &&
                     topo->joints[j].second == SX_MEMBER_GROUND &&
                     strcmp(topo->poles[topo->joints[j].first].name, "a_1") == 0,
                 "N = %d: j_11 on a_1 by the ground", n);
    int once = 1;
    for (j = 0; j < topo->joint_count; j++) {
        once = once && seen[j] == 1;
    }
    sx_test_true(once, "N = %d: the helpers name every joint exactly once", n);
    free(seen);
    sx_topology_destroy(topo);
}

static void read_line(const char *path, char *buf, size_t len)
{
    buf[0] = '\0';
    FILE *f = fopen(path, "r");
    if (f != NULL) {
        if (fgets(buf, (int)len, f) == NULL) {
            buf[0] = '\0';
        }
        fclose(f);
    }
    buf[strcspn(buf, "\n")] = '\0';
}

/* Equal as numbers (-0 is written as 0, every other value bit for bit). */
static int same_values(const double *a, const double *b, size_t n)
{
    for (size_t i = 0; i < n; i++) {
        if (a[i] != b[i] || (a[i] != 0.0 && memcmp(&a[i], &b[i], sizeof a[i]) != 0)) {
            return 0;
        }
    }
    return 1;
}

/* N = 1: the headers spelled out, a few awkward values written and read back exactly. */
static void check_files(void)
{
    sx_topology *topo = sx_topology_create(1);
    sx_result *r = sx_result_create(topo);
    const double values[] = {0.0, -0.0, 2.675, 1.0 / 3.0, -8884.76, 5e-324, 1e300, 0.1 + 0.2};
    const size_t nv = sizeof values / sizeof values[0];
    for (size_t k = 0; k < 5; k++) {
        size_t row;
        sx_result_append(r, &row);
        r->t[row] = 0.001 * (double)k;
        r->theta[row] = values[k % nv];
        r->omega[row] = values[(k + 1) % nv];
        r->delta[row] = values[(k + 2) % nv];
        double *h = sx_result_hinge(r, row, 0);
        for (int i = 0; i < topo->point_count * SX_HINGE_FIELDS; i++) {
            h[i] = values[(k + (size_t)i) % nv] * (i + 1);
        }
        double *f = sx_result_force(r, row, 0);
        for (int i = 0; i < topo->joint_count * 2; i++) {
            f[i] = values[(k + 3 + (size_t)i) % nv];
        }
        r->prism_x[row] = values[(k + 5) % nv];
        r->drive_force[row] = values[(k + 6) % nv];
        for (int q = 0; q < SX_BASE_FIELDS; q++) {
            sx_result_base(r, row)[q] = values[(k + 7 + (size_t)q) % nv];
        }
    }
    char dir[256], err[SX_ERRLEN] = "";
    snprintf(dir, sizeof dir, "/tmp/sx-test-topology-%d", (int)getpid());
    sx_test_true(sx_result_write(r, topo, dir, err, sizeof err) == SX_OK, "write: %s", err);
    const char *const headers[SX_RESULT_FILES] = {
        "t,theta,omega,delta,drive_force",
        "t,i_11_x,i_11_y,i_11_vx,i_11_vy,i_11_ax,i_11_ay,i_12_x,i_12_y,i_12_vx,i_12_vy,i_12_ax,"
        "i_12_ay,j_11_x,j_11_y,j_11_vx,j_11_vy,j_11_ax,j_11_ay,j_12_x,j_12_y,j_12_vx,j_12_vy,"
        "j_12_ax,j_12_ay,k_1_x,k_1_y,k_1_vx,k_1_vy,k_1_ax,k_1_ay",
        "t,k_1_fx,k_1_fy,k_1_mag,i_11_fx,i_11_fy,i_11_mag,j_11_fx,j_11_fy,j_11_mag,prism_x,"
        "base_fx,base_fy,base_mz"};
    const char *const files[SX_RESULT_FILES] = {"trajectory.csv", "hinges.csv", "forces.csv"};
    for (int i = 0; i < SX_RESULT_FILES; i++) {
        sx_test_true(strcmp(sx_result_file_names[i], files[i]) == 0, "file name %d", i);
        char path[512], line[2048];
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        read_line(path, line, sizeof line);
        sx_test_true(strcmp(line, headers[i]) == 0, "%s header '%s'", files[i], line);
        int commas = 0;
        for (const char *p = headers[i]; *p; p++) {
            commas += *p == ',';
        }
        sx_test_true(sx_result_file_columns(topo, (sx_result_file)i) == commas + 1,
                     "%s: %d columns", files[i], commas + 1);
    }
    sx_result *back = NULL;
    sx_topology *topo_back = NULL;
    sx_test_true(sx_result_read(dir, &back, &topo_back, err, sizeof err) == SX_OK, "read: %s",
                 err);
    if (back != NULL) {
        int same = back->rows == r->rows;
        for (size_t k = 0; same && k < r->rows; k++) {
            same = same_values(&back->t[k], &r->t[k], 1) &&
                   same_values(&back->theta[k], &r->theta[k], 1) &&
                   same_values(&back->omega[k], &r->omega[k], 1) &&
                   same_values(&back->delta[k], &r->delta[k], 1) &&
                   same_values(&back->prism_x[k], &r->prism_x[k], 1) &&
                   same_values(&back->drive_force[k], &r->drive_force[k], 1) &&
                   same_values(sx_result_base(back, k), sx_result_base(r, k), SX_BASE_FIELDS) &&
                   same_values(sx_result_hinge(back, k, 0), sx_result_hinge(r, k, 0),
                               (size_t)topo->point_count * SX_HINGE_FIELDS) &&
                   same_values(sx_result_force(back, k, 0), sx_result_force(r, k, 0),
                               (size_t)topo->joint_count * 2);
        }
        sx_test_true(same, "the values read back are the values written");
    }
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd) != 0) { /* housekeeping, not a check of the code under test */
        fprintf(stderr, "test_topology: could not remove %s\n", dir);
    }
    sx_result_destroy(back);
    sx_topology_destroy(topo_back);
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

static void check_peak(void)
{
    sx_topology *topo = sx_topology_create(3);
    sx_result *r = sx_result_create(topo);
    int joint = 7;
    size_t row = 7;
    double mag = 7.0;
    sx_test_true(sx_result_peak_force(r, topo, &joint, &row, &mag) == 0 && joint == -1 &&
                     row == 0 && mag == 0.0,
                 "no rows: no peak");
    unsigned seed = 12345;
    for (size_t k = 0; k < 50; k++) {
        size_t kk;
        sx_result_append(r, &kk);
        for (int j = 0; j < topo->joint_count; j++) {
            double *f = sx_result_force(r, kk, j);
            seed = seed * 1103515245u + 12345u;
            f[0] = (double)(seed >> 8) / 16777216.0 * 200.0 - 100.0;
            seed = seed * 1103515245u + 12345u;
            f[1] = (double)(seed >> 8) / 16777216.0 * 200.0 - 100.0;
        }
    }
    /* the peak planted at row 31, joint 4 (3-4-5: magnitude exactly 500), a tie later
     * at row 40, joint 1, and a NaN that must be skipped */
    sx_result_force(r, 31, 4)[0] = 300.0;
    sx_result_force(r, 31, 4)[1] = -400.0;
    sx_result_force(r, 40, 1)[0] = -400.0;
    sx_result_force(r, 40, 1)[1] = 300.0;
    sx_result_force(r, 10, 2)[0] = NAN;
    sx_test_true(sx_result_peak_force(r, topo, &joint, &row, &mag) == 1, "peak found");
    sx_test_true(joint == 4 && row == 31, "peak at joint %d row %zu, expected 4, 31", joint, row);
    sx_test_abs(mag, 500.0, 0.0, "peak magnitude");
    sx_result_destroy(r);
    sx_topology_destroy(topo);
}

int main(void)
{
    for (int n = 1; n <= 8; n++) {
        check_joints(n);
    }
    check_files();
    check_peak();

    sx_integrator integ = SX_INTEGRATOR_RK8PD;
    sx_test_true(strcmp(sx_integrator_name(SX_INTEGRATOR_RK8PD), "rk8pd") == 0 &&
                     strcmp(sx_integrator_name(SX_INTEGRATOR_RK4), "rk4") == 0,
                 "integrator names");
    sx_test_true(sx_integrator_parse("rk4", &integ) == SX_OK && integ == SX_INTEGRATOR_RK4,
                 "rk4 parses");
    sx_test_true(sx_integrator_parse("rk8pd", &integ) == SX_OK && integ == SX_INTEGRATOR_RK8PD,
                 "rk8pd parses");
    sx_test_true(sx_integrator_parse("RK4", &integ) == SX_ERR_INPUT &&
                     sx_integrator_parse("rk", &integ) == SX_ERR_INPUT &&
                     integ == SX_INTEGRATOR_RK8PD,
                 "other names refused, the value unchanged");

    sx_test_true(strcmp(sx_status_message(SX_OK), "success") == 0 &&
                     strcmp(sx_status_message(SX_ERR_INPUT), "bad input") == 0 &&
                     strcmp(sx_status_message(SX_ERR_INTERRUPTED), "interrupted") == 0 &&
                     strcmp(sx_status_message((sx_status)99), "unknown status") == 0,
                 "status messages");
    sx_test_true(sx_status_exit_code(SX_OK) == 0 && sx_status_exit_code(SX_ERR_INPUT) == 2 &&
                     sx_status_exit_code(SX_ERR_INTERRUPTED) == 130 &&
                     sx_status_exit_code(SX_ERR_NUMERIC) == 1,
                 "exit codes");
    return sx_test_summary("test_topology");
}
