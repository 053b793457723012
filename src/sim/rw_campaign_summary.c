/* railwear — summary.json of a campaign: the case, every step (reference dimensions,
 * wear, cracks, zones, indices, RCF values of every wheel and rail), the rail steps,
 * the forecast and the measured points against the simulation. */
#include "rw_campaign_summary.h"

#include <math.h>
#include <stdio.h>

#include "railwear/error.h"
#include "railwear/json.h"
#include "rw_campaign_io.h"

static void json_rcf(rw_json *j, const rw_campaign_rcf_values *v)
{
    rw_json_kv_number(j, "surface_ratchetting_share", v->surface_share);
    rw_json_kv_number(j, "fi_surf_max", v->fi_max);
    rw_json_kv_number(j, "p0_sigma_y_max", v->r_max);
}

static void json_dims(rw_json *j, const rw_refdims *d)
{
    rw_json_kv_number(j, "Sh", rw_campaign_io_mm(d->Sh));
    rw_json_kv_number(j, "Sd", rw_campaign_io_mm(d->Sd));
    rw_json_kv_number(j, "qR", rw_campaign_io_mm(d->qR));
    rw_json_kv_number(j, "Hb", rw_campaign_io_mm(d->Hb));
    rw_json_kv_number(j, "Lbe", rw_campaign_io_mm(d->Lbe));
    rw_json_kv_number(j, "Qr", rw_campaign_io_mm(d->Qr));
}

/* The RCF values of column c (wheels, then the left and right rail) of step k. */
static const rw_campaign_rcf_values *rcf_of(const rw_campaign *cp, const rw_campaign_results *res, size_t k,
                                            size_t c)
{
    return &res->rcf[k * ((size_t)cp->nwheels + 2) + c];
}

/* The wheels of step k: dimensions, wear, cracks, RCF values, by wheel name. */
static void json_step_wheels(rw_json *j, const rw_campaign *cp, const rw_campaign_results *res, size_t k)
{
    const rw_step_record *r = &cp->steps[k];
    char nm[32];
    rw_json_key(j, "wheels");
    rw_json_begin_object(j);
    for (int w = 0; w < r->nwheels; w++) {
        const rw_wheel_record *wr = &r->wheels[w];
        rw_vehicle_wheel_name(nm, sizeof nm, w);
        rw_json_key(j, nm);
        rw_json_begin_object(j);
        json_dims(j, &wr->dims);
        rw_json_kv_number(j, "max_wear_mm", wr->max_wear_mm);
        rw_json_kv_string(j, "wear_zone", rw_refdims_zone_name(wr->wear_zone));
        rw_json_kv_number(j, "max_crack_mm", wr->max_crack_mm);
        if (wr->crack_zone >= 0)
            rw_json_kv_string(j, "crack_zone", rw_refdims_zone_name(wr->crack_zone));
        else
            rw_json_kv_string(j, "crack_zone", NULL);
        if (res->rcf)
            json_rcf(j, rcf_of(cp, res, k, (size_t)w));
        rw_json_end_object(j);
    }
    rw_json_end_object(j);
}

/* Step k: its mileage and run, indices, wheels and rails. */
static void json_step(rw_json *j, const rw_campaign *cp, const rw_campaign_results *res, size_t k)
{
    const rw_step_record *r = &cp->steps[k];
    rw_json_begin_object(j);
    rw_json_kv_int(j, "rail_step", r->rail_step);
    rw_json_kv_int(j, "wheel_step", r->wheel_step);
    rw_json_kv_number(j, "mileage_km", r->mileage_km);
    rw_json_kv_number(j, "km_step", r->km_step);
    rw_json_kv_number(j, "max_wear_mm", r->max_wear_mm);
    rw_json_kv_number(j, "rail_passes_before", r->rail_passes_before);
    rw_json_kv_number(j, "dynamics_wall_s", r->dyn_wall_s);
    rw_json_kv_number(j, "dynamics_sim_s", r->dyn_sim_s);
    rw_json_kv_number(j, "ambient_temperature_C", r->ambient_temperature);
    if (cp->iacc) {
        rw_json_key(j, "indices");
        rw_step_indices_json(j, &r->indices);
    }
    json_step_wheels(j, cp, res, k);
    if (res->rcf) {
        rw_json_key(j, "rail_rcf");
        rw_json_begin_object(j);
        for (int side = 0; side < 2; side++) {
            rw_json_key(j, side ? "right" : "left");
            rw_json_begin_object(j);
            json_rcf(j, rcf_of(cp, res, k, (size_t)cp->nwheels + (size_t)side));
            rw_json_end_object(j);
        }
        rw_json_end_object(j);
    }
    rw_json_end_object(j);
}

static void json_rail_steps(rw_json *j, const rw_campaign *cp)
{
    rw_json_key(j, "rail_steps");
    rw_json_begin_array(j);
    for (int k = 0; k < cp->nrail; k++) {
        const rw_rail_record *rr = &cp->rail_records[k];
        rw_json_begin_object(j);
        rw_json_kv_int(j, "rail_step", rr->rail_step);
        rw_json_kv_number(j, "passes", rr->passes);
        rw_json_kv_number(j, "passes_total", rr->passes_total);
        rw_json_kv_number(j, "max_wear_mm", rr->max_wear_mm);
        rw_json_end_object(j);
    }
    rw_json_end_array(j);
}

/* The measured points (Hb, Lbe, Qr) beside the simulation at their mileage, and the
 * rms difference of each over the points after mileage 0. */
static void json_measured(rw_json *j, const rw_campaign *cp, const rw_campaign_results *res)
{
    static const char *const q[3] = {"Hb", "Lbe", "Qr"};
    rw_json_key(j, "measured");
    rw_json_begin_object(j);
    rw_json_kv_string(j, "file", cp->c->measured);
    rw_json_key(j, "points");
    rw_json_begin_array(j);
    double se[3] = {0, 0, 0};
    int ne[3] = {0, 0, 0};
    for (size_t i = 0; i < res->measured.nrows; i++) {
        double km = rw_csv_at(&res->measured, i, res->measured_col[0]);
        rw_json_begin_object(j);
        rw_json_kv_number(j, "mileage_km", km);
        for (int k = 0; k < 3; k++) {
            double sim = rw_campaign_results_simulated_at(cp, k, km) * 1e3;
            double meas = rw_csv_at(&res->measured, i, res->measured_col[k + 1]);
            char key[32];
            snprintf(key, sizeof key, "%s_measured", q[k]);
            rw_json_kv_number(j, key, meas);
            snprintf(key, sizeof key, "%s_simulated", q[k]);
            rw_json_kv_number(j, key, sim);
            if (isfinite(sim) && km > 0) {
                se[k] += (sim - meas) * (sim - meas);
                ne[k]++;
            }
        }
        rw_json_end_object(j);
    }
    rw_json_end_array(j);
    rw_json_key(j, "rms_mm");
    rw_json_begin_object(j);
    for (int k = 0; k < 3; k++)
        rw_json_kv_number(j, q[k], ne[k] ? sqrt(se[k] / ne[k]) : NAN);
    rw_json_end_object(j);
    rw_json_end_object(j);
}

/* The case, the new wheel, the steps, the rail steps, the forecast, the measured. */
static int json_summary(rw_json *j, const rw_campaign *cp, const rw_campaign_results *res)
{
    rw_json_begin_object(j);
    rw_json_kv_string(j, "case", cp->c->name);
    rw_json_kv_string(j, "vehicle", cp->c->vehicle.name);
    rw_json_kv_string(j, "line", cp->c->line.name);
    rw_json_kv_number(j, "line_length_km", cp->line_length / 1000.0);
    rw_json_kv_string(j, "report_wheel", cp->c->campaign.report_wheel);
    rw_json_kv_number(j, "wall_s", cp->wall_s);
    if (cp->c->campaign.until_mileage > 0) {
        rw_json_kv_number(j, "until_mileage_km", cp->c->campaign.until_mileage);
        rw_json_kv_bool(j, "until_mileage_reached", cp->until_reached);
    }
    rw_json_key(j, "new_wheel");
    rw_json_begin_object(j);
    json_dims(j, &cp->refdims_new);
    rw_json_end_object(j);
    rw_json_key(j, "steps");
    rw_json_begin_array(j);
    for (size_t k = 0; k < cp->nsteps; k++)
        json_step(j, cp, res, k);
    rw_json_end_array(j);
    json_rail_steps(j, cp);
    if (cp->c->forecast.enabled) {
        rw_forecast_result fr;
        RW_CHECK(rw_campaign_results_forecast(cp, &fr));
        rw_json_key(j, "forecast");
        rw_json_begin_object(j);
        rw_json_kv_string(j, "wheel", cp->c->campaign.report_wheel);
        rw_json_key(j, "result");
        rw_forecast_json(j, &fr);
        rw_json_end_object(j);
    }
    if (res->have_measured)
        json_measured(j, cp, res);
    rw_json_end_object(j);
    return 0;
}

int rw_campaign_summary_write(rw_campaign *cp, const rw_campaign_results *res)
{
    rw_atomic_file f;
    RW_CHECK(rw_campaign_io_open(&f, cp, "summary.json"));
    rw_json j;
    rw_json_init(&j, f.fp, 2);
    int rc = json_summary(&j, cp, res);
    if (rc == 0)
        rc = rw_json_finish(&j); /* which checks the stream for write errors */
    return rw_atomic_finish(&f, rc);
}
