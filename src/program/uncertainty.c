/* The casting's scatter propagated by Monte Carlo (program.h, "Uncertainty").
 *
 * Every sample is independent: its draws come from GSL's taus2 generator seeded by a
 * bijective 32-bit hash of the seed's hash plus the sample's index (distinct seeds for every
 * sample of a run of up to 2^32), so a sample's values do not depend on which
 * thread draws it or when; the per-sample results go to arrays indexed by sample and the
 * statistics are taken afterwards, in sample order, by one thread. The same seed gives the
 * same bits with any number of threads. */
#include "bubblecast/program.h"

#include "bubblecast/material.h"
#include "core/core.h"

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <gsl/gsl_statistics_double.h>
#include <math.h>
#include <omp.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

bc_program_scatter bc_program_scatter_default(void)
{
    bc_program_scatter s = {0.1, 20, 0.1, 0.05, 2e-5, 3, 0.1, 0};
    return s;
}

/* splitmix64's finaliser (Steele, Lea & Flood 2014): a bijective mix of 64 bits. */
static uint64_t mix64(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/* A bijective mix of 32 bits (the "lowbias32" finaliser, Wellons 2018): the seeds of
 * consecutive samples, distinct for every run of up to 2^32 samples, decorrelated before
 * they seed taus2 (whose own seeding is linear, and reads 32 bits). */
static uint32_t mix32(uint32_t x)
{
    x ^= x >> 16;
    x *= 0x7feb352dU;
    x ^= x >> 15;
    x *= 0x846ca68bU;
    x ^= x >> 16;
    return x;
}

static double draw(gsl_rng *r, double sd, int uniform)
{
    if (!(sd > 0))
        return 0;
    return uniform ? gsl_ran_flat(r, -sd, sd) : gsl_ran_gaussian_ziggurat(r, sd);
}

typedef struct mc_sample {
    double h_i;
    int castable, in_order;
} mc_sample;

/* One sample: the fingers cast and inflated forward with its draws. */
static void one_sample(gsl_rng *g, const bc_cast_def *b, const bc_scaling_law *law,
                       const bc_program_finger *t, const bc_program_fingers_result *d,
                       const bc_program_scatter *sc, const double *pgrid, double *hf, double *pk,
                       double *kp, mc_sample *out)
{
    int n = d->n, u = sc->uniform;
    bc_material m = b->material;
    m.mu0 *= 1 + draw(g, sc->mu0, u);
    m.cure_time += draw(g, sc->cure_time, u);
    m.exponent += draw(g, sc->exponent, u);
    double G = m.shear_modulus * (1 + draw(g, sc->shear_modulus, u));
    double R = b->radius + draw(g, sc->radius, u);
    double ca = d->ca * (1 + draw(g, sc->speed, u));
    double tw[BC_PROGRAM_MAX_FINGERS];
    for (int k = 0; k < n; k++)
        tw[k] = d->finger[k].wait_time + draw(g, sc->timing, u);
    out->castable = 0;
    out->in_order = 0;
    out->h_i = NAN;
    /* every output NaN unless the whole sample is castable */
    double lh[BC_PROGRAM_MAX_FINGERS], lp[BC_PROGRAM_MAX_FINGERS];
    for (int k = 0; k < n; k++)
        hf[k] = pk[k] = NAN;
    for (int k = 0; kp && k < n; k++)
        kp[k] = NAN;
    if (!(m.mu0 > 0 && m.cure_time > 0 && m.exponent >= 0 && G > 0 && R > 0 && ca > 0))
        return;
    double h_i = bc_cast_film_thickness(R, ca, b->beta);
    if (!(h_i > 0))
        return;
    out->h_i = h_i;
    for (int k = 0; k < n; k++) {
        /* a turn before the drawn bubble has left the sample, or after the cure */
        if (!(tw[k] >= d->inject_time + d->length / (d->speed * ca / d->ca) && tw[k] < m.cure_time))
            return;
        double J = bc_material_fluidity_integral(&m, tw[k], m.cure_time);
        double h = bc_cast_apex_thickness(R, m.density, b->gravity, J, h_i), p;
        if (!(h > 0 && h < h_i) ||
            bc_scaling_pressure(law, t[k].angle / t[k].length, R, G, h, &p, NULL) != BC_OK) {
            bc_clear_error();
            return;
        }
        lh[k] = h;
        lp[k] = p;
    }
    /* kappa at the last pressure of the grid: at the others it is (P / P_last)^alpha times
     * it, in every sample (the scaling law), so one value per finger holds every band */
    for (int k = 0; kp && k < n; k++)
        if (bc_scaling_curvature(law, pgrid[BC_PROGRAM_MC_PRESSURES - 1], R, G, lh[k], &kp[k],
                                 NULL) != BC_OK) {
            bc_clear_error();
            for (int r = 0; r < n; r++)
                kp[r] = NAN;
            return;
        }
    for (int k = 0; k < n; k++) {
        hf[k] = lh[k];
        pk[k] = lp[k];
    }
    out->castable = 1;
    int ok = 1;
    for (int j = 0; j < n && ok; j++)
        for (int k = 0; k < n && ok; k++)
            /* (fingers of one activation pressure have no order between them) */
            if (t[j].pressure < t[k].pressure && !(pk[j] < pk[k]))
                ok = 0;
    out->in_order = ok;
}

/* The band of v[0..count) (reordered in place): the mean and standard deviation, and the
 * quantiles between the order statistics around q (count - 1), by GSL's selection (linear
 * time: a sort would cost more than the samples themselves). */
static bc_program_band band(double *v, int count)
{
    bc_program_band b = {NAN, NAN, NAN, NAN, NAN};
    if (count < 1)
        return b;
    b.mean = gsl_stats_mean(v, 1, (size_t)count);
    b.sd = count > 1 ? gsl_stats_sd_m(v, 1, (size_t)count, b.mean) : 0;
    double q[3] = {0.025, 0.5, 0.975}, *dst[3] = {&b.q025, &b.q500, &b.q975};
    for (int i = 0; i < 3; i++) {
        double x = q[i] * (count - 1);
        size_t lo = (size_t)floor(x), hi = lo + 1 < (size_t)count ? lo + 1 : lo;
        double a = gsl_stats_select(v, 1, (size_t)count, lo);
        double c = hi == lo ? a : gsl_stats_select(v, 1, (size_t)count, hi);
        *dst[i] = a + (x - (double)lo) * (c - a);
    }
    return b;
}

/* The older progress hook told through an observer that never stops the run. */
static int progress_adapter(const bc_event *e, void *user)
{
    const bc_program_progress *p = user;
    p->report(p->user, e->done, e->total);
    return 0;
}

int bc_program_fingers_mc(const bc_cast_def *base, const bc_scaling_law *law,
                          const bc_program_finger *targets, const bc_program_fingers_result *d,
                          const bc_program_scatter *sc, int samples, unsigned long seed,
                          int threads, bc_program_mc_result *out, double *h_f_samples,
                          const bc_program_progress *progress)
{
    bc_observer obs = {NULL, NULL};
    if (progress && progress->report) {
        obs.fn = progress_adapter;
        obs.user = (void *)progress;
    }
    return bc_program_fingers_mc_observe(base, law, targets, d, sc, samples, seed, threads, out,
                                         h_f_samples, &obs);
}

int bc_program_fingers_mc_observe(const bc_cast_def *base, const bc_scaling_law *law,
                                  const bc_program_finger *targets,
                                  const bc_program_fingers_result *d, const bc_program_scatter *sc,
                                  int samples, unsigned long seed, int threads,
                                  bc_program_mc_result *out, double *h_f_samples,
                                  const bc_observer *observer)
{
    if (!base || !law || !targets || !d || !sc || !out)
        return bc_error(BC_ERR_INVALID, "program Monte Carlo: NULL argument");
    memset(out, 0, sizeof *out);
    if (!d->feasible || d->n < 1)
        return bc_error(BC_ERR_INVALID, "program Monte Carlo: the design is not feasible");
    if (samples < 1 || samples > 10000000)
        return bc_error(BC_ERR_INVALID, "program Monte Carlo: samples = %d: must be 1 to 10^7",
                        samples);
    if (threads < 0 || threads > 1024)
        return bc_error(BC_ERR_INVALID, "program Monte Carlo: threads = %d: must be 0 to 1024",
                        threads);
    const double *sd[7] = {&sc->mu0,    &sc->cure_time, &sc->exponent, &sc->shear_modulus,
                           &sc->radius, &sc->timing,    &sc->speed};
    static const char *const names[7] = {
        "scatter mu0",    "scatter cure_time", "scatter exponent", "scatter shear_modulus",
        "scatter radius", "scatter timing",    "scatter speed"};
    static const char *const units[7] = {"", "s", "", "", "m", "s", ""};
    int s;
    for (int i = 0; i < 7; i++)
        if ((s = bc_check_range(names[i], *sd[i], units[i], 0, false, i == 4 ? 1e-3 : 1e4, false)))
            return s;
    int n = d->n;
    size_t ns = (size_t)samples * (size_t)n;
    double pmax = 0;
    for (int k = 0; k < n; k++)
        pmax = fmax(pmax, targets[k].pressure);
    for (int q = 0; q < BC_PROGRAM_MC_PRESSURES; q++)
        out->kappa_pressure[q] = 1.25 * pmax * (q + 1) / BC_PROGRAM_MC_PRESSURES;
    double *hf = bc_malloc(sizeof(double) * ns), *pk = bc_malloc(sizeof(double) * ns);
    double *kp = bc_malloc(sizeof(double) * ns);
    mc_sample *ms = bc_malloc(sizeof(mc_sample) * (size_t)samples);
    double *buf = bc_malloc(sizeof(double) * (size_t)samples);
    if (!hf || !pk || !kp || !ms || !buf) {
        bc_free(hf), bc_free(pk), bc_free(kp), bc_free(ms), bc_free(buf);
        return bc_error(BC_ERR_NOMEM, "program Monte Carlo: out of memory for %d samples", samples);
    }
    double t0 = bc_wall_time();
    int nt = threads > 0 ? threads : omp_get_max_threads(), failed = 0, used = 1;
    /* In blocks, so that the observer can be told (and stop the run) between them; each
     * sample's generator is seeded by its index, so neither the blocks nor the threads change
     * a result. done: the samples drawn when the run ends. */
    const int observed = observer && observer->fn;
    const int blocks = observed && samples >= 20 ? 20 : 1;
    int done = samples, cancelled = 0;
    for (int blk = 0; blk < blocks && !failed && !cancelled; blk++) {
        const int first = (int)((long long)samples * blk / blocks);
        const int last = (int)((long long)samples * (blk + 1) / blocks);
#pragma omp parallel num_threads(nt) reduction(| : failed)
        {
#pragma omp single
            used = omp_get_num_threads();
            gsl_rng *g = gsl_rng_alloc(gsl_rng_taus2);
            if (!g)
                failed = 1;
#pragma omp for schedule(static)
            for (int i = first; i < last; i++) {
                if (!g)
                    continue;
                gsl_rng_set(g, (unsigned long)mix32((uint32_t)mix64((uint64_t)seed) + (uint32_t)i));
                one_sample(g, base, law, targets, d, sc, out->kappa_pressure,
                           hf + (size_t)i * (size_t)n, pk + (size_t)i * (size_t)n,
                           kp + (size_t)i * (size_t)n, &ms[i]);
            }
            gsl_rng_free(g);
        }
        if (observed && !failed) {
            bc_event e = bc_event_step("Monte Carlo", BC_EVENT_SAMPLE, last, samples);
            /* (a stop asked after the last block comes when nothing is left to stop) */
            if (bc_observe(observer, &e) && last < samples) {
                cancelled = 1;
                done = last;
            }
        }
    }
    if (failed) {
        bc_free(hf), bc_free(pk), bc_free(kp), bc_free(ms), bc_free(buf);
        return bc_error(BC_ERR_NOMEM, "program Monte Carlo: out of memory for a generator");
    }
    out->samples = done;
    out->threads = used;
    int c = 0, ord = 0;
    for (int i = 0; i < done; i++)
        if (ms[i].castable) {
            buf[c++] = ms[i].h_i;
            ord += ms[i].in_order;
        }
    out->castable = c;
    out->in_order = c > 0 ? (double)ord / c : NAN;
    if (c == 0 && cancelled) {
        bc_program_band none = {NAN, NAN, NAN, NAN, NAN};
        out->h_i = none;
        for (int k = 0; k < n; k++) {
            out->h_f[k] = out->pressure[k] = none;
            for (int q = 0; q < BC_PROGRAM_MC_PRESSURES; q++)
                out->kappa[k][q] = none;
        }
    } else if (c == 0) {
        bc_free(hf), bc_free(pk), bc_free(kp), bc_free(ms), bc_free(buf);
        return bc_error(BC_ERR_INFEASIBLE,
                        "program Monte Carlo: none of the %d samples is castable (a turn after "
                        "the cure or before the injection, or a film thinner than its "
                        "membrane): the scatter is too wide for this recipe",
                        samples);
    }
    out->h_i = band(buf, c);
    for (int k = 0; k < n; k++) {
        if (c == 0)
            break;
        int m = 0;
        for (int i = 0; i < done; i++)
            if (ms[i].castable)
                buf[m++] = hf[(size_t)i * (size_t)n + (size_t)k];
        out->h_f[k] = band(buf, m);
        m = 0;
        for (int i = 0; i < done; i++)
            if (ms[i].castable)
                buf[m++] = pk[(size_t)i * (size_t)n + (size_t)k];
        out->pressure[k] = band(buf, m);
        m = 0;
        for (int i = 0; i < done; i++)
            if (ms[i].castable)
                buf[m++] = kp[(size_t)i * (size_t)n + (size_t)k];
        bc_program_band top = band(buf, m);
        for (int q = 0; q < BC_PROGRAM_MC_PRESSURES; q++) {
            double f =
                pow(out->kappa_pressure[q] / out->kappa_pressure[BC_PROGRAM_MC_PRESSURES - 1],
                    law->exponent);
            bc_program_band *b = &out->kappa[k][q];
            b->mean = f * top.mean, b->sd = f * top.sd;
            b->q025 = f * top.q025, b->q500 = f * top.q500, b->q975 = f * top.q975;
        }
    }
    if (h_f_samples) {
        size_t nd = (size_t)done * (size_t)n;
        memcpy(h_f_samples, hf, sizeof(double) * nd);
        for (size_t i = nd; i < ns; i++)
            h_f_samples[i] = NAN;
    }
    bc_free(hf), bc_free(pk), bc_free(kp), bc_free(ms), bc_free(buf);
    out->time_s = bc_wall_time() - t0;
    if (cancelled)
        return bc_error(BC_CANCELLED,
                        "program Monte Carlo: stopped by the observer after %d of %d samples", done,
                        samples);
    return BC_OK;
}
