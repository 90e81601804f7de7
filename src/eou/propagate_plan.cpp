// Propagator construction: model/well validation and the per-term plan.
// docs/error-model.md §2.2, §4.5, §4.6; see propagate_impl.hpp.
#include "eou/propagate_impl.hpp"

namespace eou {

Propagator::Impl::Impl(const ToolModel& model, const WellGeometry& w, const WellParameters& params,
                       PropagationOptions opt, bool streaming)
    : own(streaming ? w : WellGeometry{}), well{streaming ? &own : &w, 0},
      complete(!streaming), options(opt), mp(model.parameters),
      clock(well, model.parameters.gyro, opt.time) {
    if (options.block_size == 0) options.block_size = 256;
    check_lengths(w);
    const std::size_t n = w.md.size();

    WellParameters p = params;
    p.fill_from(mp.well);
    vertical_limit = p.vertical_inc_limit.value_or(mp.vertical_inc_limit);
    full_first_interval = mp.first_station_full_interval && n > 0 && w.md[0] == 0.0;

    for (const auto& t : model.terms) {
        if (!t.enabled) continue;
        terms.push_back(&t);
    }
    plans.resize(terms.size());
    // Every missing well parameter (and a missing time source) is collected over all terms and
    // reported in one message (docs/cli.md "Well parameters").
    std::vector<MissingParameter> missing;
    for (std::size_t i = 0; i < terms.size(); ++i) {
        const ErrorTerm& t = *terms[i];
        Plan& pl = plans[i];
        pl.term = &t;
        pl.sigma = t.magnitude;
        pl.mode = t.propagation;
        auto require = [&](const std::optional<double>& v, const char* what,
                           const char* flag, const char* key) {
            if (!v) note_missing(missing, t, what, flag, key);
        };
        auto check_carry = [](const ErrorTerm& term) {
            if (term.carry == Carry::FreezeAboveMax && !term.active_inc_max)
                throw ModelError(format_location(term.where) + ": term " + term.code +
                                 ": carry: freeze_above_max needs active_inc.max");
            if (term.carry == Carry::InitOnly && !term.active_inc_min)
                throw ModelError(format_location(term.where) + ": term " + term.code +
                                 ": carry: init_only needs active_inc.min");
        };
        // A carry freezes a pointwise weight (built-in or formula); XCL vectors and continuous
        // recurrences have no weight to freeze, so a carry there is refused, not ignored.
        if (t.carry != Carry::None &&
            (t.weighting == Weighting::XCLH || t.weighting == Weighting::XCLA ||
             weighting_is_recurrence(t.weighting)))
            throw ModelError(format_location(t.where) + (t.where.file.empty() ? "" : ": ") +
                             "term " + t.code + ": carry is only possible for a built-in "
                             "pointwise weighting or a formula term (docs/ipm-yaml.md §5); "
                             "expected no carry on an XCL or continuous-gyro term");
        switch (t.weighting) {
        case Weighting::XCLH:
            pl.kind = Kind::Xclh;
            pl.random_including_k = true;
            break;
        case Weighting::XCLA:
            pl.kind = Kind::Xcla;
            pl.random_including_k = true;
            break;
        case Weighting::Formula: {
            pl.kind = Kind::Formula;
            auto make = [&](const std::string& text) {
                Formula f(text, &vars, t.where);
                for (FormulaNeed need : f.needs()) {
                    switch (need) {
                    case FormulaNeed::Dip: require(p.dip, "magnetic dip", "--dip DEG", "dip_deg"); break;
                    case FormulaNeed::BField: require(p.btotal, "total magnetic field", "--btotal NT", "btotal_nT"); break;
                    case FormulaNeed::GField: require(p.gravity, "gravity", "--gravity M/S2", "gravity_mps2"); break;
                    case FormulaNeed::Latitude: require(p.latitude, "latitude", "--latitude DEG", "latitude_deg"); break;
                    case FormulaNeed::Declination: require(p.declination, "declination", "--declination DEG", "declination_deg"); break;
                    case FormulaNeed::Convergence: require(p.convergence, "grid convergence", "--convergence DEG", "convergence_deg"); break;
                    case FormulaNeed::Time:
                        throw ModelError(format_location(t.where) + ": term " + t.code +
                                         " uses the gyro time base (dT, RunningSpeed), which "
                                         "formula terms do not support yet");
                    case FormulaNeed::None: break;
                    }
                }
                return f;
            };
            pl.f_depth.emplace(make(t.formula.depth));
            pl.f_inc.emplace(make(t.formula.inclination));
            pl.f_azi.emplace(make(t.formula.azimuth));
            if (t.formula.has_singular) {
                pl.f_north.emplace(make(t.formula.north));
                pl.f_east.emplace(make(t.formula.east));
                pl.f_vert.emplace(make(t.formula.vertical));
            }
            check_carry(t);
            // One initialisation error per continuous section (docs/error-model.md §4.6 step 3).
            pl.split_sections = t.carry == Carry::InitOnly;
            break;
        }
        default:
            if (weighting_is_recurrence(t.weighting)) {
                if (!clock.has_time()) {
                    note_missing(missing, t, nullptr, nullptr, nullptr);
                    break;
                }
                pl.kind = Kind::Recurrence;
                pl.exact_rw = t.recurrence.type == RecurrenceType::RandomWalk &&
                              mp.gyro.random_walk_propagation == RandomWalkPropagation::Exact &&
                              t.propagation != Propagation::Random;
                // Random-walk realisations of different sections are independent
                // (docs/error-model.md §4.6 step 4); one drift-rate source spans them all.
                pl.split_sections = t.recurrence.type == RecurrenceType::RandomWalk;
                break;
            }
            if (!weighting_is_pointwise(t.weighting))
                throw ModelError(format_location(t.where) + ": term " + t.code +
                                 ": weighting " + std::string(weighting_name(t.weighting)) +
                                 " is not supported here");
            pl.kind = Kind::Pointwise;
            check_carry(t);
            // One initialisation error per continuous section (docs/error-model.md §4.6 step 3).
            pl.split_sections = t.carry == Carry::InitOnly;
            if (weighting_is_magnetic(t.weighting)) {
                require(p.btotal, "total magnetic field", "--btotal NT", "btotal_nT");
                require(p.dip, "magnetic dip", "--dip DEG", "dip_deg");
                require(p.declination, "declination", "--declination DEG", "declination_deg");
            }
            if (weighting_needs_gravity(t.weighting)) {
                require(p.gravity, "gravity", "--gravity M/S2", "gravity_mps2");
            }
            if (weighting_needs_latitude(t.weighting)) {
                require(p.latitude, "latitude", "--latitude DEG", "latitude_deg");
                // Gyrocompassing weights divide by the horizontal earth rate Ω·cos(lat):
                // at a pole it is 0 (cos(pi/2) rounds to 6e-17, giving ~1e32 m² instead of
                // an error). never a meaningless number.
                if (p.latitude && std::abs(std::cos(*p.latitude)) < 1e-9)
                    throw ModelError(format_location(t.where) +
                                     (t.where.file.empty() ? "" : ": ") + "term " + t.code +
                                     " (gyrocompassing) divides by the horizontal earth rate, "
                                     "which is 0 at latitude " +
                                     std::to_string(*p.latitude * 180.0 / 3.14159265358979323846) +
                                     " deg; expected a latitude strictly between -90 and 90 deg");
            }
            break;
        }
    }
    if (!missing.empty()) throw ModelError(missing_parameters_message(missing));
    declination = p.declination.value_or(0.0);
    convergence = p.convergence.value_or(0.0);
    latitude = p.latitude.value_or(0.0);
    consts.gravity = p.gravity.value_or(0.0);
    consts.btotal = p.btotal.value_or(0.0);
    consts.tan_dip = std::tan(p.dip.value_or(0.0));
    consts.cos_dip = std::cos(p.dip.value_or(0.0));
    consts.horizontal_earth_rate = mp.earth_rate * std::cos(latitude);
    consts.noise_reduction_factor = mp.noise_reduction_factor;

    vars.dip = p.dip.value_or(0.0);
    vars.bfield = consts.btotal;
    vars.gfield = consts.gravity;
    vars.lat = latitude;
    vars.earth_rate = mp.earth_rate;
    vars.noise_reduction_factor = mp.noise_reduction_factor;
    vars.xcl_tortuosity = mp.xcl_tortuosity;
    vars.misalignment_min_course_length = mp.misalignment_min_course_length;
    vars.vertical_inc_limit = vertical_limit;
    vars.running_speed = mp.gyro.running_speed.value_or(0.0);

    const std::size_t bs = options.block_size;
    for (auto* v : {&md, &dmd, &tvd, &inc, &si, &ci, &sa, &ca, &sm, &cm, &mis, &cp, &cpf, &wd})
        v->assign(bs, 0.0);
    fresh.assign(bs, 0);
    tau.assign(bs, 0.0);
    for (int c = 0; c < 3; ++c) {
        h[c].assign(bs, 0.0);
        l[c].assign(bs, 0.0);
        pd[c].assign(bs, 0.0);
        pfd[c].assign(bs, 0.0);
        q[c].assign(bs, 0.0);
    }
    for (auto& v : total) v.assign(bs, 0.0);
    if (options.per_term) per_term.assign(plans.size() * kComponents, std::vector<double>(bs));
    if (options.term_vectors) {
        term_vec.assign(plans.size() * 3, std::vector<double>(bs, 0.0));
        std::size_t random = 0;
        for (const Plan& pl : plans) random += random_vectors(pl) ? 1 : 0;
        if (random > 0) incr_vec.assign(plans.size() * 6, std::vector<double>());
        for (std::size_t t = 0; t < plans.size(); ++t)
            if (random_vectors(plans[t]))
                for (int c = 0; c < 6; ++c) incr_vec[t * 6 + static_cast<std::size_t>(c)].assign(bs, 0.0);
    }
}

// Per-station trigonometry is evaluated once (four calls per station); the magnetic
// azimuth's sine and cosine follow by the angle-difference identities.

} // namespace eou
