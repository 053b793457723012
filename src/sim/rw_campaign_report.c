/* railwear — report.md of a campaign: the run in words, the reported wheel step by
 * step, its RCF indices, the rails, the forecast, the measurements against the
 * simulation and the running-safety warnings. */
#include "rw_campaign_report.h"

#include <math.h>
#include <stdio.h>

#include "railwear/error.h"
#include "railwear/safety.h"
#include "rw_campaign_io.h"

int rw_campaign_report_write(rw_campaign *cp, const rw_campaign_results *res)
{
    rw_atomic_file f;
    RW_CHECK(rw_campaign_io_open(&f, cp, "report.md"));
    FILE *o = f.fp;
    const rw_case *c = cp->c;
    fprintf(o, "# railwear report: %s\n\n", c->name);
    if (c->description && c->description[0])
        fprintf(o, "%s\n\n", c->description);
    char step[48];
    rw_case_wheel_step_text(step, sizeof step, &c->campaign, 1);
    fprintf(o, "Vehicle %s (%zu wheel pairs) on line %s (%.2f km). %d rail step(s) of %.2f mm x %d wheel "
               "step(s) of %s. Wall time %.1f s.\n\n",
            c->vehicle.name, cp->npairs, c->line.name, cp->line_length / 1000.0, c->campaign.rail_steps,
            c->campaign.rail_step_depth * 1e3, c->campaign.wheel_steps, step, cp->wall_s);
    if (cp->ndir > 1)
        fprintf(o, "Two-way running (campaign.operation shuttle): every wheel step runs the line out and back, "
                   "the vehicle turned on the return trip; wheels are named by their places on the way out, "
                   "and the mileage counts both ways.\n\n");
    if (c->campaign.step_scaling == RW_STEP_FIXED_MILEAGE)
        fprintf(o, "Every wheel step is %.6g km long (campaign.step_scaling fixed_mileage), whatever it wears.\n\n",
                c->campaign.wheel_step_km);
    else
        fprintf(o, "D_step of a wheel step is measured on %s.\n\n",
                c->campaign.step_scaling == RW_STEP_WHEEL_MEAN ? "the wear averaged over all wheels (002 eq. 26)"
                                                                 : "the deepest wear of the most worn wheel");
    fprintf(o, "## Wheel %s\n\n", c->campaign.report_wheel);
    fprintf(o, "| rail step | wheel step | mileage km | Sh | Sd | qR | Hb | Lbe | Qr | max wear mm | wear zone | "
               "max crack mm | crack zone |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    const rw_refdims *d0 = &cp->refdims_new;
    fprintf(o, "| 1 | 0 | 0 | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | 0 | | 0 | |\n", rw_campaign_io_mm(d0->Sh),
            rw_campaign_io_mm(d0->Sd), rw_campaign_io_mm(d0->qR), rw_campaign_io_mm(d0->Hb), rw_campaign_io_mm(d0->Lbe), rw_campaign_io_mm(d0->Qr));
    for (size_t k = 0; k < cp->nsteps; k++) {
        const rw_step_record *r = &cp->steps[k];
        const rw_wheel_record *w = &r->wheels[cp->report_wheel];
        fprintf(o, "| %d | %d | %.0f | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f | %.3f | %s | %.3f | %s |\n",
                r->rail_step, r->wheel_step, r->mileage_km, rw_campaign_io_mm(w->dims.Sh), rw_campaign_io_mm(w->dims.Sd),
                rw_campaign_io_mm(w->dims.qR), rw_campaign_io_mm(w->dims.Hb), rw_campaign_io_mm(w->dims.Lbe), rw_campaign_io_mm(w->dims.Qr),
                w->max_wear_mm, rw_refdims_zone_name(w->wear_zone), w->max_crack_mm,
                w->crack_zone >= 0 ? rw_refdims_zone_name(w->crack_zone) : "");
    }
    if (res->rcf) {
        fprintf(o, "\n## RCF risk indices, wheel %s\n\nShare of the running in surface ratchetting "
                   "(FI_surf > 0), maximum FI_surf and p0/sigma_y of each wheel step "
                   "(steps/rRR_wWW/rcf_indices.csv).\n\n| rail step | wheel step | mileage km | surface ratchetting %% | "
                   "max FI_surf | max p0/sigma_y |\n|---|---|---|---|---|---|\n",
                c->campaign.report_wheel);
        for (size_t k = 0; k < cp->nsteps; k++) {
            const rw_step_record *r = &cp->steps[k];
            const rw_campaign_rcf_values *v = &res->rcf[k * ((size_t)cp->nwheels + 2) + (size_t)cp->report_wheel];
            fprintf(o, "| %d | %d | %.0f | %.2f | %.3f | %.2f |\n", r->rail_step, r->wheel_step, r->mileage_km,
                    100.0 * v->surface_share, v->fi_max, v->r_max);
        }
    }
    if (cp->nrail > 0) {
        fprintf(o, "\n## Rails\n\n| rail step | vehicle passes | total passes | max rail wear mm |\n|---|---|---|---|\n");
        for (int k = 0; k < cp->nrail; k++)
            fprintf(o, "| %d | %.0f | %.0f | %.3f |\n", cp->rail_records[k].rail_step, cp->rail_records[k].passes,
                    cp->rail_records[k].passes_total, cp->rail_records[k].max_wear_mm);
    }
    if (cp->c->forecast.enabled) {
        rw_forecast_result fr;
        if (rw_campaign_results_forecast(cp, &fr) == 0) {
            fprintf(o, "\n## Re-profiling forecast\n\n");
            rw_forecast_markdown(o, &fr, cp->c->campaign.report_wheel);
        }
    }
    if (res->have_measured) {
        fprintf(o, "\n## Measured vs simulated (%s, first rail step)\n\n", c->measured);
        fprintf(o, "| mileage km | Hb meas | Hb sim | Lbe meas | Lbe sim | Qr meas | Qr sim |\n|---|---|---|---|---|---|---|\n");
        for (size_t i = 0; i < res->measured.nrows; i++) {
            double km = rw_csv_at(&res->measured, i, res->measured_col[0]);
            fprintf(o, "| %.0f", km);
            for (int k = 0; k < 3; k++)
                fprintf(o, " | %.2f | %.2f", rw_csv_at(&res->measured, i, res->measured_col[k + 1]),
                        rw_campaign_results_simulated_at(cp, k, km) * 1e3);
            fprintf(o, " |\n");
        }
    }
    /* running-safety warnings of the runs made by this process (safety.h) */
    fprintf(o, "\n");
    if (rw_safety_summary_markdown(o, &cp->safety) < 0) {
        rw_atomic_abort(&f);
        return RW_ERROR(RW_EIO, "report.md: running-safety section");
    }
    return rw_campaign_io_commit(&f);
}
