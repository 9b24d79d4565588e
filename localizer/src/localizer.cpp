#include "lanemap/localizer/localizer.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <unordered_map>

namespace lanemap::loc {

void fuse_with_map_error(IcpResult& r, const Pose2& prior, const Eigen::Matrix3d& prior_information, const Eigen::Matrix3d& map_covariance) {
    // The registration holds the prior already: its information is the prior's plus the
    // measurement's, I_m = C^-1 - P^-1 (clamped to what the matches say, never negative), and its
    // offset from the prior gives the measurement's information vector b = C^-1 d. The measurement's
    // covariance gains the map's, (I_m^-1 + M)^-1 = I_m - K I_m with K = I_m (I_m + M^-1)^-1 (no
    // inverse of I_m, which is singular along a straight road), and is fused with the prior again.
    const Eigen::Matrix3d c_inv = r.covariance.inverse();
    Eigen::Matrix3d im = c_inv - prior_information;
    im = 0.5 * (im + im.transpose()).eval();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(im);
    im = es.eigenvectors() * es.eigenvalues().cwiseMax(0.0).asDiagonal() * es.eigenvectors().transpose();
    const Eigen::Vector3d d(r.pose.x - prior.x, r.pose.y - prior.y, wrap_pi(r.pose.theta - prior.theta));
    const Eigen::Vector3d b = c_inv * d;
    const Eigen::Matrix3d k = im * (im + map_covariance.inverse()).inverse();
    const Eigen::Matrix3d im_map = im - k * im;
    const Eigen::Matrix3d post = prior_information + 0.5 * (im_map + im_map.transpose());
    const Eigen::Vector3d delta = post.ldlt().solve(b - k * b);
    r.pose = {prior.x + delta.x(), prior.y + delta.y(), wrap_pi(prior.theta + delta.z())};
    r.covariance = post.inverse();
}

namespace {

// The map's error as a covariance of (x, y, theta) in the local frame, for a car heading `heading`.
Eigen::Matrix3d map_covariance(const LineAccuracy& a, double heading) {
    const double c = std::cos(heading), s = std::sin(heading);
    Eigen::Matrix2d rot;
    rot << c, -s, s, c;
    const Eigen::Vector2d var(a.along_m * a.along_m, a.across_m * a.across_m);
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    m.topLeftCorner<2, 2>() = rot * var.asDiagonal() * rot.transpose();
    const double heading_rad = a.heading_deg * kPi / 180.0;
    m(2, 2) = heading_rad * heading_rad;
    return m;
}

} // namespace

Localizer::Localizer(MapSource& map, const CameraModel& camera, LocalizeOptions options)
    : map_(map), o_(std::move(options)), detector_(o_.detector, camera) {}

TrajRow Localizer::step(const RasterImage& frame, const Oxts& ox, double time) {
    if (!started_ && !ox.has_fix()) {
        // Nothing to start from (the log begins in a tunnel): the row says so and holds the record.
        TrajRow row;
        row.time = time, row.lat = ox.lat(), row.lon = ox.lon(), row.heading = ox.yaw();
        row.gnss_lat = ox.lat(), row.gnss_lon = ox.lon(), row.gnss_fix = false;
        row.covariance = Eigen::Vector3d(1e4, 1e4, 1).asDiagonal();
        row.fallback = Fallback::no_fix;
        return row;
    }
    if (!proj_) {
        proj_.emplace(LonLat{ox.lon(), ox.lat()});
        local_map_ = std::make_unique<LocalMap>(map_, *proj_, 70.0, 20.0, o_.across_lines);
    }
    const Point2 g = proj_->forward({ox.lon(), ox.lat()});
    const double sg = o_.gnss_sigma > 0 ? o_.gnss_sigma : std::clamp(ox.pos_accuracy(), 0.3, 20.0);
    // The GNSS's error split: a slow bias, a state of its own, and the rest (see LocalizeOptions).
    const double s_slow = o_.gnss_slow_share * sg, s_rest = o_.gnss_rest_share * sg;
    // Prediction from odometry (speed and yaw rate), or the first fix.
    Pose2 pred;
    Eigen::Matrix3d P;
    double step_m = 0; // distance driven since the last frame
    if (!started_) {
        pred = {g.x, g.y, ox.yaw()};
        P = Eigen::Vector3d(sg * sg, sg * sg, o_.heading_sigma * o_.heading_sigma).asDiagonal();
        bias_ = GnssBias::at_first_fix(s_slow);
    } else {
        const double dt = std::max(0.0, time - last_time_);
        const double v = last_oxts_.vf(), w = last_oxts_.wu();
        const double mid = pose_.theta + 0.5 * w * dt;
        pred = {pose_.x + v * dt * std::cos(mid), pose_.y + v * dt * std::sin(mid), wrap_pi(pose_.theta + w * dt)};
        const double yaw_mid = last_oxts_.yaw() + 0.5 * w * dt;
        track_ += v * dt * Eigen::Vector2d(std::cos(yaw_mid), std::sin(yaw_mid));
        Eigen::Matrix3d J = Eigen::Matrix3d::Identity();
        J(0, 2) = -v * dt * std::sin(mid), J(1, 2) = v * dt * std::cos(mid);
        // Odometry noise over this step, in the frame of the motion: along the track from the speed,
        // across it a little, heading from the yaw rate (see LocalizeOptions). A speed scale error
        // and a gyro bias last (odometry_correlation_s): counted as white noise that grows over that
        // time as much as the lasting error does, so the GNSS can still bound the drift along the
        // road where the map cannot.
        const double ds = std::fabs(v) * dt;
        step_m = ds;
        if (since_registration_m_ >= 0) since_registration_m_ += ds;
        const double lasting = std::sqrt(std::max(1.0, o_.odometry_correlation_s / std::max(dt, 1e-3)));
        const double s_along = o_.speed_error * ds * lasting + o_.speed_noise * dt + 0.002;
        const double s_across = o_.course_offset * ds * lasting + 0.002;
        const double s_head = (o_.yaw_rate_noise + o_.gyro_bias * lasting) * dt + o_.yaw_rate_error * std::fabs(w) * dt;
        Eigen::Matrix2d R;
        R << std::cos(mid), -std::sin(mid), std::sin(mid), std::cos(mid);
        P = J * cov_ * J.transpose();
        P.topLeftCorner<2, 2>() += R * Eigen::Vector2d(s_along * s_along, s_across * s_across).asDiagonal() * R.transpose();
        P(2, 2) += s_head * s_head;
        bias_.predict(J, dt, o_.gnss_slow_tau_s, s_slow);
    }
    // The prior: prediction, GNSS (position less the bias) and the OXTS heading, one Kalman update of
    // pose and bias together. The rest of the GNSS error wanders too, not independent from frame to
    // frame: each fix counts as 1 / (correlation time / frame interval) of an independent one, so a
    // run of fixes does not pull harder than one fix per correlation time can.
    const double dt_fix = started_ ? std::max(time - last_time_, 1e-3) : o_.gnss_correlation_s;
    const double sg_eff2 = s_rest * s_rest * std::max(1.0, o_.gnss_correlation_s / dt_fix);
    TrajRow row;
    row.gnss_fix = ox.has_fix();
    // A multipath jump: the fix leaps away from where odometry takes the car, by more than any fix
    // moves from the one before (gnss_jump_m), and stays there a while. Such fixes are not used until
    // they come back to where the fixes lay before the leap (within half of it), or for longer than a
    // jump lasts (then it was the pose that was off). A pose that drifts away from the fixes (an
    // outage, a junction taken wrong) is no leap: those fixes are used, and pull it back.
    bool use_fix = row.gnss_fix;
    if (!row.gnss_fix) {
        has_fix_offset_ = false, in_jump_ = false;
    } else if (started_) {
        const Eigen::Vector2d off(g.x - pred.x, g.y - pred.y);
        if (in_jump_) {
            if ((off - jump_base_).norm() < 0.5 * jump_size_ || time - jump_since_ > o_.gnss_reject_max_s) in_jump_ = false;
        } else if (has_fix_offset_ && (off - fix_offset_).norm() > o_.gnss_jump_m) {
            in_jump_ = true, jump_base_ = fix_offset_, jump_size_ = (off - fix_offset_).norm(), jump_since_ = time;
        }
        if (in_jump_) {
            use_fix = false, row.gnss_rejected = true;
        } else {
            fix_offset_ = off, has_fix_offset_ = true;
        }
    }
    // With the bias a state, the first fix is the prediction already (without, it is fused once more,
    // as it always was). The OXTS heading is the INS's own fusion: taken as it is, frame by frame
    // (also without a fix).
    const Mat5 S0 = bias_.joint_cov(P);
    const Vec5 s0 = bias_.joint_mean({pred.x, pred.y, pred.theta});
    const bool fuse_fix = use_fix && (started_ || !o_.gnss_bias_state());
    const double heading_innovation = wrap_pi(ox.yaw() - pred.theta);
    const Eigen::Vector2d fix_innovation(g.x - (pred.x + bias_.mean.x()), g.y - (pred.y + bias_.mean.y()));
    auto fuse = [&](double a, Mat5& S) {
        return update_pose_bias(s0, S0, heading_innovation, o_.heading_sigma * o_.heading_sigma, fuse_fix && a > 0, fix_innovation,
                                sg_eff2 / a, S);
    };
    Mat5 S;
    Vec5 mu = fuse(1.0, S);
    // GNSS moves the pose at most gnss_max_rate beyond the prediction: after an outage the drift the
    // odometry gathered comes back over seconds, not in one jump. The fix then counts for less (its
    // information scaled down until the move fits), so the covariance stays honest.
    const double max_step = o_.gnss_max_rate * dt_fix;
    if (started_ && fuse_fix && std::hypot(mu(0) - pred.x, mu(1) - pred.y) > max_step) {
        double lo = 0, hi = 1;
        for (int it = 0; it < 30; ++it) {
            const double a = 0.5 * (lo + hi);
            const Vec5 m = fuse(a, S);
            (std::hypot(m(0) - pred.x, m(1) - pred.y) > max_step ? hi : lo) = a;
        }
        mu = fuse(lo, S);
    }
    const Pose2 prior{mu(0), mu(1), wrap_pi(mu(2))};
    const Eigen::Matrix3d prior_cov = S.topLeftCorner<3, 3>();
    const Eigen::Matrix3d info = prior_cov.inverse();
    // Detect and register.
    const auto dets = detector_.detect(frame.pixels.data(), frame.width, frame.height, frame.stride(), ox.roll(), ox.pitch());
    std::vector<IcpPoint> pts;
    std::vector<float> strengths;
    for (const auto& d : dets) strengths.push_back(d.strength);
    float median = 1;
    if (!strengths.empty()) {
        std::nth_element(strengths.begin(), strengths.begin() + static_cast<long>(strengths.size() / 2), strengths.end());
        median = std::max(strengths[strengths.size() / 2], 1e-3f);
    }
    // Runs of paint longer than any dash: each chain's extent on the ground.
    std::unordered_map<int, std::array<float, 4>> extent; // chain: min x, max x, min y, max y
    if (o_.solid_run_m > 0)
        for (const auto& d : dets) {
            if (d.chain < 0) continue;
            auto [it, fresh] = extent.try_emplace(d.chain, std::array<float, 4>{d.x, d.x, d.y, d.y});
            auto& e = it->second;
            if (!fresh) e = {std::min(e[0], d.x), std::max(e[1], d.x), std::min(e[2], d.y), std::max(e[3], d.y)};
        }
    auto solid_run = [&](int chain) {
        if (chain < 0 || o_.solid_run_m <= 0) return false;
        const auto& e = extent.at(chain);
        return std::hypot(e[1] - e[0], e[3] - e[2]) > o_.solid_run_m;
    };
    const std::size_t stride = std::max<std::size_t>(1, (dets.size() + o_.max_points - 1) / std::max<std::size_t>(o_.max_points, 1));
    for (std::size_t i = 0; i < dets.size(); i += stride) {
        const auto& d = dets[i];
        // A pixel's footprint grows with the distance: a point r metres ahead is placed about r / r0
        // times worse than one at r0 = full_weight_range_m, so beyond r0 it weighs (r0 / r)^2.
        const double r = std::hypot(d.x, d.y), r0 = o_.full_weight_range_m;
        double range_w = r > r0 ? (r0 / r) * (r0 / r) : 1.0;
        // ... and the map's error there is not the map's error here: beyond r0 a point tells of the
        // lines over map_correlation_m farther on, which may lie off where the car is.
        if (r > r0 && o_.map_correlation_m > 0) range_w *= std::exp(-((r - r0) / o_.map_correlation_m) * ((r - r0) / o_.map_correlation_m));
        pts.push_back(IcpPoint::at({d.x, d.y}, d.angle, std::clamp(static_cast<double>(d.strength / median), 0.2, 3.0) * range_w, solid_run(d.chain)));
    }
    const int errors_before = local_map_->errors();
    const auto& segs = local_map_->around({prior.x, prior.y});
    row.map_error = local_map_->errors() != errors_before;
    // The registration is used only where it is a fit: enough matched points, and lines that lie on
    // the map's (residual RMS). Otherwise the prior stands: a few points matched by chance (a pole's
    // foot, paint the map lacks) or a zebra's stripes matched a stripe off would pull the pose away
    // and the next frames would follow.
    // Matches must also be a fair share of what the detector saw: a few dozen of a thousand points
    // lying on a line by chance (a rail, a kerb beside a map line) are no registration.
    const int min_matched = std::max(o_.min_matches, static_cast<int>(std::ceil(o_.min_matched_share * static_cast<double>(pts.size()))));
    // A good fit leaves residuals of the detections' own noise and of the map's lines among
    // themselves (a lane width the tags do not give): the gate grows with the map's stated error.
    const double residual_gate = std::max(o_.max_residual_rms, 2.0 * std::hypot(o_.icp.point_sigma, o_.map_accuracy.across_m));
    auto is_fit = [&](const IcpResult& r) { return r.matched >= min_matched && r.residual_rms <= residual_gate; };
    // The registration starts where the prior is and a lane to either side (the car may be a lane
    // over from where GNSS puts it). Where the prior hardly knows the position along the road (an
    // outage, a junction after a long straight), it starts a lane width and two ahead and behind as
    // well: lines across the heading (a cross street's, a stop line) are a lane width apart, and a
    // start far from the right one settles on the wrong one.
    // Of the results the lowest cost wins; but where that is no fit, a fit on many points (a strong
    // registration) half a lane or more across from it wins instead: a neighbouring lane's lines can
    // cost less by matching more points loosely (a map whose lane widths are off: the real drive's
    // first frames, the right lane's residual 0.08 m against 0.28 m). A fit on a few points is no such
    // evidence (a remnant of paint beside the occluded lines).
    // The road's directions at the prior (along its heading, across to the left) and the prior's
    // sigma along it; the gates below use them too.
    const Eigen::Vector2d along(std::cos(prior.theta), std::sin(prior.theta)), across(-along.y(), along.x());
    const double s_along = std::sqrt(std::max(0.0, along.dot(prior_cov.topLeftCorner<2, 2>() * along)));
    struct Start {
        int hypothesis;
        double left, ahead; // lane widths
    };
    std::vector<Start> starts{{0, 0, 0}};
    if (o_.hypotheses) {
        starts.push_back({1, 1, 0}), starts.push_back({2, -1, 0});
        if (s_along > o_.along_search_sigma_m)
            for (const double k : {1.0, -1.0, 2.0, -2.0}) starts.push_back({0, 0, k});
    }
    std::vector<std::pair<IcpResult, int>> results; // and the start's hypothesis
    for (const auto& st : starts) {
        const Eigen::Vector2d at = Eigen::Vector2d(prior.x, prior.y) + o_.lane_width * (st.left * across + st.ahead * along);
        results.emplace_back(icp_register(pts, segs, {at.x(), at.y(), prior.theta}, prior, info, o_.icp), st.hypothesis);
    }
    const auto across_of = [&](const IcpResult& r) { return across.dot(Eigen::Vector2d(r.pose.x - prior.x, r.pose.y - prior.y)); };
    std::size_t pick = 0;
    for (std::size_t i = 1; i < results.size(); ++i)
        if (results[i].first.cost < results[pick].first.cost) pick = i;
    if (!is_fit(results[pick].first)) {
        const double lane_of_best = across_of(results[pick].first);
        std::size_t other = results.size();
        for (std::size_t i = 0; i < results.size(); ++i)
            if (is_fit(results[i].first) && results[i].first.matched >= o_.map_disagree_matches &&
                std::fabs(across_of(results[i].first) - lane_of_best) > 0.5 * o_.lane_width &&
                (other == results.size() || results[i].first.cost < results[other].first.cost))
                other = i;
        if (other < results.size()) pick = other;
    }
    IcpResult best = results[pick].first;
    row.hypothesis = results[pick].second;
    const bool fits = is_fit(best); // the fit test, before the gates below
    row.icp_used = fits;
    if (segs.empty()) row.fallback = Fallback::no_map;
    else if (best.matched < min_matched) row.fallback = Fallback::few_matches;
    else if (best.residual_rms > residual_gate) row.fallback = Fallback::residual;
    // Along the road the map says little, and what it says can alias (two stop lines, a crossing's
    // stripes): a jump along the heading well beyond what the prior allows is such an alias, not a fix.
    const double jump = along.dot(Eigen::Vector2d(best.pose.x - prior.x, best.pose.y - prior.y));
    if (row.icp_used && std::fabs(jump) > std::max(o_.min_along_gate_m, o_.along_gate_sigmas * s_along)) {
        row.icp_used = false;
        row.fallback = Fallback::jump_along;
    }
    // Across the road the prior bounds the move too: a registration that lands a lane or more away
    // from where GNSS and odometry put the car, beyond what their covariance allows, matched other
    // lines (a tram's rails, a kerb, a map drawn off the paint), and the pose would follow it for good.
    const Eigen::Vector2d raw_lines(best.pose.x, best.pose.y); // where the lines put the car, before any offset is taken off
    const Eigen::Vector2d lines_rel = raw_lines - track_;       // ... against the INS's dead reckoning
    double move_across = across.dot(Eigen::Vector2d(best.pose.x - prior.x, best.pose.y - prior.y));
    const double s_across = std::sqrt(std::max(0.0, across.dot(prior_cov.topLeftCorner<2, 2>() * across)));
    // Lines that fit well but lie off to one side, less than half a lane, further than odometry can
    // have taken the car since the last registration, alike on a few frames in a row: the map is drawn
    // off the paint here. From then on a registration that finds the lines as far off is used less
    // that offset (the lines' shape still holds the car in its lane, the offset is the map's), one
    // that does not is not used; the lines back where odometry has the car end the stretch.
    // Only a registration on many points vouches for the pose: what weak ones (a remnant of worn
    // paint, a line matched to another) moved it since counts as doubt too.
    if (since_strong_m_ >= 0) since_strong_m_ += step_m;
    odometer_m_ += step_m;
    disagree_since_m_ += step_m;
    // How far across the INS's dead reckoning can have drifted since the last strong registration.
    const double reckoning_sigma = std::hypot(sigma_across_at_registration_, o_.course_offset * std::max(since_strong_m_, 0.0));
    const double disagree_sigma = std::hypot(reckoning_sigma, weak_moves_m_);
    // The offset is the map's as a whole: a vector, so that on a road at an angle it holds the part
    // across that road (and the part along, which the lines there cannot see). Through a turn no
    // registration is used; after it, lines off by the vector's part across confirm it, lines where
    // odometry has the car end it, and so do 100 m without a confirmation.
    const bool steady = std::fabs(wrap_pi(prior.theta - last_prior_heading_)) < 0.01;
    steady_frames_ = steady ? steady_frames_ + 1 : 0;
    last_prior_heading_ = prior.theta;
    if (map_disagrees_ && (unconfirmed_m_ += step_m) > o_.map_unconfirmed_m) map_disagrees_ = false;
    const bool turning = map_disagrees_ && std::fabs(wrap_pi(prior.theta - disagree_heading_)) > o_.map_disagree_turn && steady_frames_ < 10;
    if (map_disagrees_ && steady_frames_ >= 10) disagree_heading_ = prior.theta;
    const double expect = across.dot(map_offset_);
    auto relatch = [&](bool keep_along) {
        // Seen on map_disagree_frames frames in a row, alike: the map's offset across the road here.
        if (!disagree_moves_.empty() && std::fabs(move_across - disagree_moves_.back()) > o_.map_consistent_m) disagree_moves_.clear();
        disagree_moves_.push_back(move_across);
        if (static_cast<int>(disagree_moves_.size()) < o_.map_disagree_frames) return false;
        double mean = 0;
        for (double m : disagree_moves_) mean += m / static_cast<double>(disagree_moves_.size());
        map_offset_ = mean * across + (keep_along ? along.dot(map_offset_) : 0.0) * along;
        disagree_moves_.clear();
        map_disagrees_ = true, disagree_heading_ = prior.theta, unconfirmed_m_ = 0;
        disagree_since_m_ = o_.map_creep_window_m; // seen whole: the offset holds (see the creep below)
        return true;
    };
    if (turning) {
        if (row.icp_used) row.icp_used = false, row.fallback = Fallback::map_disagrees;
    } else if (row.icp_used && std::fabs(move_across) <= 0.5 * o_.lane_width) {
        if (map_disagrees_ && std::fabs(move_across - expect) <= 2 * o_.map_consistent_m) {
            // As far off as the map's offset says: used, less the offset. Over the first
            // map_creep_window_m the offset follows the lines (a stretch drawn off creeps in over
            // the metres the camera sees ahead); then it holds, and the lines' shape keeps the car.
            row.fallback = Fallback::map_disagrees, row.map_offset = move_across;
            if (disagree_since_m_ < o_.map_creep_window_m) {
                // The median of the frames so far: one frame on a few points must not move it.
                disagree_seen_.push_back(across.dot(lines_rel - disagree_ref_));
                std::vector<double> seen = disagree_seen_;
                std::nth_element(seen.begin(), seen.begin() + static_cast<long>(seen.size() / 2), seen.end());
                map_offset_ += (seen[seen.size() / 2] - expect) * across;
            }
            best.pose.x -= map_offset_.x(), best.pose.y -= map_offset_.y();
            move_across -= across.dot(map_offset_);
            if (std::fabs(expect) > o_.map_agree_m) unconfirmed_m_ = 0;
            disagree_moves_.clear();
        } else if (map_disagrees_ && (std::fabs(move_across) <= o_.map_agree_m ||
                                      (row.hypothesis == 0 && std::fabs(move_across) < o_.map_disagree_m &&
                                       std::fabs(move_across) < std::fabs(move_across - expect)))) {
            // The lines are back where odometry has the car: within map_agree_m, or nearer it than the
            // offset and nearer than the map is ever taken to be off (map_disagree_m): no new offset.
            map_disagrees_ = false;
        } else if (map_disagrees_) {
            // Off by another offset: not used; seen anew when it repeats (on fits from the prior: one
            // that settled from a lane over, where a stretch ends and its lines part, is no offset).
            row.icp_used = false, row.fallback = Fallback::map_disagrees, row.map_offset = move_across;
            if (row.hypothesis == 0) relatch(true);
            else disagree_moves_.clear();
        } else if (best.matched >= o_.map_disagree_matches && since_strong_m_ >= 0 &&
                   std::fabs(move_across) > std::max(o_.map_disagree_m, o_.map_disagree_sigmas * disagree_sigma)) {
            // A candidate: held back while it repeats; taken as the map's fault when it has.
            row.icp_used = false, row.fallback = Fallback::map_disagrees;
            if (relatch(false)) row.map_offset = move_across;
        } else {
            disagree_moves_.clear();
        }
    }
    // The lines' watch (LocalizeOptions::lines_watch_s): this frame's vote (+1 left, -1 right: strong
    // lines a lane over, refused as a jump, and no fit as good in the pose's lane), and whether the
    // window has voted for that side.
    const bool jumped = row.icp_used && std::fabs(move_across) > std::max(o_.min_across_gate_m, o_.across_gate_sigmas * s_across);
    int lines_side = 0;
    {
        const double lane = o_.lane_width, m = std::fabs(move_across);
        // (Not on a road seen restriped: its lines fit a lane over as well, and the lane is the one seen.)
        // (A jump passed the fit test: row.icp_used is only ever cleared before this.)
        if (jumped && restriped_since_m_ < 0 && best.matched >= o_.map_disagree_matches && m > 0.5 * lane && m < 1.5 * lane) {
            bool own_holds = false; // a fit in the pose's lane that costs about as little
            for (const auto& [r, h] : results)
                if (std::fabs(across_of(r)) < 0.5 * lane && is_fit(r) && r.cost <= best.cost + o_.lane_watch_cost_margin) own_holds = true;
            if (!own_holds) lines_side = move_across > 0 ? 1 : -1;
        }
        lines_watch_.push_back({time, static_cast<double>(lines_side)});
        while (time - lines_watch_.front()[0] > o_.lines_watch_s) lines_watch_.pop_front();
    }
    auto lines_agree = [&]() {
        if (lines_side == 0 || time - lines_watch_.front()[0] < 0.9 * o_.lines_watch_s) return false;
        int votes = 0;
        for (const auto& w : lines_watch_) votes += w[1] == lines_side;
        if (votes < o_.lines_watch_share * static_cast<double>(lines_watch_.size())) return false;
        // The lines alone do not move it (a road restriped ahead fits a lane over too): the fixes over
        // the window lie on that side, by a quarter lane or more on average.
        double sum = 0;
        int n = 0;
        for (const auto& w : lane_watch_)
            if (time - w[0] <= o_.lines_watch_s) sum += w[1], ++n;
        return n > 0 && lines_side * sum / n > 0.25 * o_.lane_width;
    };
    bool lines_moved = false;
    if (jumped) {
        row.icp_used = false;
        row.fallback = Fallback::jump_across;
        lines_moved = lines_agree();
        if (lines_moved) {
            row.icp_used = true, row.fallback = Fallback::lane_from_lines;
            pending_lane_ = lines_side, pending_lane_count_ = o_.lane_change_frames - 1; // seen over the watch
        }
    }
    // A registration on few points (a remnant of paint, or no paint at all: a kerb, the foot of a
    // wall, the lower edge of a parked car, matched to the line beside it) vouches for little: where
    // it puts the car further across from where the INS's dead reckoning carries the last strong
    // registration than the reckoning can have drifted since, it is not used. Against the prior
    // such a fit can pass (the prior's sigma grows while no fit is used, and a single line fits any
    // offset); against the reckoning it cannot. (Before a strong registration, or after a turn
    // from its heading, there is nothing to hold it against.)
    if (row.icp_used && best.matched < o_.map_disagree_matches && since_strong_m_ >= 0 &&
        std::fabs(wrap_pi(prior.theta - strong_heading_)) < o_.map_creep_turn) {
        const double dev = across.dot(Eigen::Vector2d(best.pose.x, best.pose.y) - track_ - strong_rel_);
        if (std::fabs(dev) > std::max(o_.map_disagree_m, o_.map_disagree_sigmas * reckoning_sigma)) {
            row.icp_used = false;
            row.fallback = Fallback::weak_off;
        }
    }
    // A road restriped (or a line the map lacks): seen from the prior, some lines lie on the map's and
    // another inside the road on none. The map's lines then fit a pose off across the road as well as
    // the right one (a lane of the map wider than the paint's pulls the car off its lane, a lane over
    // on the surveyed map): the car stays where odometry and GNSS have it, and the lane is the one
    // seen. (A prior off the lines altogether leaves no line on the map's: not this.)
    // Once seen, it holds for restriped_hold_m of road wherever a line the map lacks is in view: the
    // map's lines there may fit a pose a lane over with few of them on the paint.
    if (restriped_since_m_ >= 0 && (restriped_since_m_ += step_m) > o_.restriped_hold_m) restriped_since_m_ = -1;
    if (row.icp_used && std::fabs(move_across) > o_.map_disagree_m && !dets.empty()) {
        int on_lines = 0;
        if (std::isfinite(unmapped_line(dets, segs, prior, {}, &on_lines))) {
            if (on_lines >= o_.restriped_on_lines) restriped_since_m_ = 0;
            if (restriped_since_m_ >= 0) row.icp_used = false, row.fallback = Fallback::restriped;
        }
    }
    // A move of half a lane or more across the road (the registration settled in a neighbouring
    // lane) is taken only when it fits on several frames in a row: one frame's alias (rails beside the
    // road, a map drawn off the paint) must not move the car a lane over.
    const int side = std::fabs(move_across) > 0.5 * o_.lane_width ? (move_across > 0 ? 1 : -1) : 0;
    if (row.icp_used && side != 0) {
        pending_lane_count_ = side == pending_lane_ ? pending_lane_count_ + 1 : 1;
        pending_lane_ = side;
        if (pending_lane_count_ < o_.lane_change_frames) {
            row.icp_used = false;
            row.fallback = Fallback::lane_unconfirmed;
        }
    } else {
        pending_lane_ = 0, pending_lane_count_ = 0;
    }
    if (lines_moved && row.icp_used) {
        lines_watch_.clear();
        moved_a_lane();
    }
    if (!row.icp_used) {
        best.pose = prior;
        best.covariance = prior_cov;
    } else {
        // The map's error stays alike over map_correlation_m of road: a frame that moved ds metres
        // adds ds / map_correlation_m of an independent look at it (standing still adds none).
        const LineAccuracy& a = o_.map_accuracy;
        if (a.across_m > 0 && a.along_m > 0 && a.heading_deg > 0) {
            const double moved = since_registration_m_ < 0 ? o_.map_correlation_m : since_registration_m_; // the first look counts whole
            const double looks = std::max(1.0, o_.map_correlation_m / std::max(moved, 1e-3));
            // Where the lines hardly constrain a direction (along a road that bends a little), the
            // slide along it that fits best answers to the lines' shape: the map's error across them,
            // seen through a geometry of weak ratio r, moves the fit by about across / sqrt(r) there.
            Eigen::Matrix3d m = map_covariance(a, prior.theta);
            const Eigen::Vector3d w(best.weak_direction.x(), best.weak_direction.y(), 0.0);
            m = m * looks + (a.across_m * a.across_m / std::max(best.weak_ratio, 1e-6)) * w * w.transpose();
            fuse_with_map_error(best, prior, info, m);
        }
    }
    // The map off from a point along the road, crept in over the last frames: where the lines put
    // the car, against the INS's own dead reckoning (track_), has moved across the road since an
    // anchor, a frame that settled the pose (map_creep_settled used registrations in a row that
    // hardly moved it) about map_creep_window_m back on the same heading. A pose that converges onto
    // the lines over frames leaves that place where it was; a map drawn off the paint moves it, and
    // the lines stay at their new place. The creep is undone (the anchor's pose carried on by dead
    // reckoning) and the offset taken as the map's from here on.
    // The same test runs while the map disagrees (once its offset holds): a stretch drawn off ends as
    // it began, its lines coming back over the metres ahead, each frame within the offset's window of
    // the last, so that against the prior the pose would follow them back and stay the offset off.
    // Against dead reckoning the lines moved back by the offset: the stretch ended.
    const double applied = across.dot(Eigen::Vector2d(best.pose.x - prior.x, best.pose.y - prior.y));
    // Anchors: the oldest within the window, else the newest before it (up to map_creep_max_m); one
    // straight stretch (in a bend the track's error along it and the lines' slide along turn across).
    // An anchor holds for the map's state it was taken in (agreeing, or off by its offset).
    if (creep_disagrees_ != map_disagrees_) creep_.clear(), crept_run_.clear(), settled_frames_ = 0, creep_disagrees_ = map_disagrees_;
    while (!creep_.empty() && ((odometer_m_ - creep_.front().at_m > o_.map_creep_window_m && creep_.size() > 1) ||
                               odometer_m_ - creep_.front().at_m > o_.map_creep_max_m ||
                               std::fabs(wrap_pi(prior.theta - creep_.front().heading)) > o_.map_creep_turn))
        creep_.pop_front();
    if (turning || segs.empty() || (map_disagrees_ && disagree_since_m_ < o_.map_creep_window_m)) {
        creep_.clear(), crept_run_.clear(), settled_frames_ = 0;
    } else if (fits && row.fallback != Fallback::jump_along && std::fabs(across.dot(raw_lines - Eigen::Vector2d(prior.x, prior.y))) < 0.5 * o_.lane_width) {
        bool taken = false, agrees = true;
        // Where the map agrees, the oldest anchor (a creep in over the window); where it disagrees, the
        // newest at least map_creep_end_m back: a stretch's end is a step over the metres ahead, and a
        // map whose error changes slowly along the road (a line bending off the paint) is no end.
        const CreepStep* anchor = creep_.empty() ? nullptr : &creep_.front();
        if (map_disagrees_) {
            anchor = nullptr;
            for (const auto& a : creep_)
                if (odometer_m_ - a.at_m >= o_.map_creep_end_m) anchor = &a;
        }
        if (anchor) {
            const CreepStep& from = *anchor;
            // The lines' offset now from the anchor's pose, and how far they moved from where they were then.
            const double offset_now = across.dot(lines_rel - from.pose);
            const double crept = offset_now - across.dot(from.offset);
            const double drift = o_.course_offset * (odometer_m_ - from.at_m);
            // While the map disagrees, only lines come back nearer the paint than the offset: the end.
            // (Lines that move further off are seen anew by the offset's own test above; where a stretch
            // ends its lines part, and a fit that settled from a lane over took 1.5 m for a new offset.)
            const bool back = !map_disagrees_ || std::fabs(offset_now) < std::fabs(crept);
            const bool off = back && std::fabs(crept) < 0.5 * o_.lane_width && std::fabs(crept) > std::max(o_.map_disagree_m, o_.map_disagree_sigmas * drift);
            // ... and stays there: the lines' new place alike on map_disagree_frames frames in a row.
            // A frame on under a third of the points the anchor had (most of the paint gone or hidden, a
            // fit on a remnant) neither shows it nor breaks the run.
            const bool counts = 3 * best.matched >= from.matched;
            if (counts && (!off || (!crept_run_.empty() && (crept > 0) != (crept_run_.back() > 0)))) crept_run_.clear();
            if (counts && off) crept_run_.push_back(crept);
            if (static_cast<int>(crept_run_.size()) > o_.map_disagree_frames) crept_run_.erase(crept_run_.begin());
            // (While the map disagrees, anchors follow the lines, so that only a step shows.)
            agrees = map_disagrees_ || std::fabs(crept) <= o_.map_agree_m;
            const auto [lo, hi] = std::minmax_element(crept_run_.begin(), crept_run_.end());
            if (static_cast<int>(crept_run_.size()) >= o_.map_disagree_frames && *hi - *lo <= 2 * o_.map_consistent_m) {
                if (map_disagrees_) {
                    // The stretch ended: the lines are back on the paint, and the pose goes across to them
                    // (along, the fused pose stands: the raw fit's slide along the road is not evidence).
                    const double to_lines = across.dot(raw_lines - Eigen::Vector2d(best.pose.x, best.pose.y));
                    best.pose.x += to_lines * across.x(), best.pose.y += to_lines * across.y();
                    map_disagrees_ = false, map_offset_.setZero();
                    row.icp_used = true, row.fallback = Fallback::none, row.map_offset = std::numeric_limits<double>::quiet_NaN();
                } else {
                    // The creep undone: the pose is the anchor's, carried on by dead reckoning.
                    const Eigen::Vector2d back_pose = track_ + from.pose;
                    best.pose.x = back_pose.x(), best.pose.y = back_pose.y();
                    best.covariance = prior_cov;
                    row.icp_used = false;
                    row.fallback = Fallback::map_disagrees, row.map_offset = offset_now;
                    map_offset_ = offset_now * across;
                    map_disagrees_ = true, disagree_heading_ = prior.theta, unconfirmed_m_ = 0, disagree_since_m_ = 0;
                    disagree_ref_ = from.pose;
                    disagree_seen_.assign(1, offset_now);
                }
                disagree_moves_.clear(), creep_.clear(), crept_run_.clear(), settled_frames_ = 0, creep_disagrees_ = map_disagrees_;
                taken = true;
            }
        }
        if (!taken) {
            settled_frames_ = row.icp_used && std::fabs(applied) < o_.map_consistent_m ? settled_frames_ + 1 : 0;
            // A new anchor only where the lines lie where the last one has them (not one inside a creep),
            // where the map agrees; where it disagrees anchors follow the lines (see `agrees` above).
            if (settled_frames_ >= o_.map_creep_settled && agrees)
                creep_.push_back({odometer_m_, prior.theta, Eigen::Vector2d(best.pose.x, best.pose.y) - track_,
                                  map_disagrees_ ? map_offset_ : Eigen::Vector2d::Zero(), best.matched});
        }
    }
    if (row.icp_used) {
        since_registration_m_ = 0;
        // A registration vouches for the pose on many points that lie on the lines closely; one whose
        // residual is near the gate matched something beside the paint too (a kerb, a car's chrome
        // strip, found with worn paint), and its move counts as doubt like a weak one's.
        if (best.matched >= o_.map_disagree_matches && best.residual_rms <= o_.vouch_residual_share * residual_gate) {
            const Eigen::Vector2d a2(-std::sin(best.pose.theta), std::cos(best.pose.theta));
            sigma_across_at_registration_ = std::sqrt(std::max(0.0, a2.dot(best.covariance.topLeftCorner<2, 2>() * a2)));
            since_strong_m_ = 0, weak_moves_m_ = 0;
            strong_rel_ = Eigen::Vector2d(best.pose.x, best.pose.y) - track_, strong_heading_ = best.pose.theta;
        } else {
            weak_moves_m_ += std::fabs(across.dot(Eigen::Vector2d(best.pose.x - prior.x, best.pose.y - prior.y)));
        }
    }
    pose_ = best.pose;
    // The lane the pose is in against where the fixes have put the car for a while: a start on a fix
    // half a lane off, or paint lost and found again a lane over, locks onto the neighbouring lane's
    // lines, which fit as well as its own, and the gates then keep it there. Fixes lying on one side by
    // more than lane_watch_share of a lane on average over lane_watch_s (their own error is a few
    // decimetres to a metre) move the pose a lane towards them, unless the lines held it in its lane
    // on a frame of that window: a GNSS bias of 2 m moved a right pose a lane left, where the lines
    // matched 144 points against 771 in its own lane, and every registration after was refused as a
    // jump back. They hold it against a side where the registration started a lane over (results
    // [1] left, [2] right; [0] from the prior, a fit) costs more by lane_watch_cost_margin, or came
    // back to the pose's lane (nothing fits a lane over).
    for (int k = 0; k < 2 && results.size() > 2 && is_fit(results[0].first); ++k) { // k: 0 left, 1 right
        const IcpResult& r0 = results[0].first;
        const IcpResult& rs = results[static_cast<std::size_t>(k + 1)].first;
        const double apart = across_of(rs) - across_of(r0);
        if (rs.cost > r0.cost + o_.lane_watch_cost_margin || std::fabs(apart) < 0.5 * o_.lane_width) lane_objected_[k] = time;
    }
    if (use_fix && started_) {
        const Eigen::Vector2d across_now(-std::sin(pose_.theta), std::cos(pose_.theta));
        lane_watch_.push_back({time, across_now.dot(Eigen::Vector2d(g.x - pose_.x, g.y - pose_.y))});
        while (!lane_watch_.empty() && time - lane_watch_.front()[0] > o_.lane_watch_s) lane_watch_.pop_front();
        if (lane_watch_.size() >= 2 && time - lane_watch_.front()[0] >= 0.9 * o_.lane_watch_s) {
            double mean = 0;
            for (const auto& w : lane_watch_) mean += w[1] / static_cast<double>(lane_watch_.size());
            const int toward = mean > 0 ? 0 : 1; // left, right
            const bool lines_object = time - lane_objected_[toward] < o_.lane_watch_s;
            if (std::fabs(mean) > o_.lane_watch_share * o_.lane_width && !lines_object) {
                const double shift = mean > 0 ? o_.lane_width : -o_.lane_width;
                pose_.x += across_now.x() * shift, pose_.y += across_now.y() * shift;
                strong_rel_ += shift * across_now;
                row.fallback = Fallback::lane_from_gnss;
                moved_a_lane();
            }
        }
    } else if (!row.gnss_fix) {
        lane_watch_.clear();
    }
    // The ICP's covariance counts detection noise only; what it shares from frame to frame (the
    // calibration, the map's own error, paint the detector centres a little off) is added so that the
    // next prediction does not hold a biased pose against new evidence.
    cov_ = best.covariance;
    if (row.icp_used) {
        cov_(0, 0) += o_.model_sigma * o_.model_sigma, cov_(1, 1) += o_.model_sigma * o_.model_sigma;
        cov_(2, 2) += o_.model_heading_sigma * o_.model_heading_sigma;
    }
    // The bias follows what the frame did to the pose where that was evidence of where the car is: a
    // strong registration on a map not found off the paint, or a lane moved to the fixes; and across
    // the road only. Along it the paint aliases (two stop lines, a crossing's stripes) and a wrong
    // slide learnt as the bias would stay for minutes: the fixes must keep their say there. Elsewhere
    // (weak or doubted registrations) the frame does not move the bias: the map must not teach the
    // GNSS its own errors, or the fixes could no longer show them. (The next fixes still credit to the
    // bias what a well-held pose leaves of them, as the joint Gaussian says.)
    // (Without the state the bias stays zero: nothing to update.)
    if (o_.gnss_bias_state()) {
        const bool learn = row.fallback == Fallback::lane_from_gnss || row.fallback == Fallback::lane_from_lines ||
                           (row.icp_used && row.fallback == Fallback::none && best.matched >= o_.map_disagree_matches);
        bias_.after_frame(mu, S, {prior.x, prior.y, prior.theta}, {pose_.x, pose_.y, pose_.theta}, cov_, learn);
    }
    started_ = true;
    last_time_ = time;
    last_oxts_ = ox;
    const LonLat ll = proj_->reverse({pose_.x, pose_.y});
    row.time = time, row.lat = ll.lat, row.lon = ll.lon, row.heading = pose_.theta, row.x = pose_.x, row.y = pose_.y;
    row.covariance = cov_;
    row.points = static_cast<int>(dets.size()), row.matched = best.matched, row.iterations = best.iterations;
    row.residual_rms = best.residual_rms, row.range = best.range, row.weak_ratio = best.weak_ratio, row.weak_direction = best.weak_direction;
    row.gnss_lat = ox.lat(), row.gnss_lon = ox.lon();
    // Paint inside the road that the map lacks, seen from where the car now is (not where the map is
    // known to lie off the paint: its lines' offset explains what is seen there).
    if (!segs.empty() && !dets.empty() && row.fallback != Fallback::map_disagrees) row.unmapped_line = unmapped_line(dets, segs, pose_);
    return row;
}

void Localizer::moved_a_lane() {
    // What was learnt against the old lane's lines no longer holds: the fixes' offsets, the creep's
    // anchors, a map offset seen.
    lane_watch_.clear(), creep_.clear();
    map_disagrees_ = false, disagree_moves_.clear();
}

const char* to_string(Fallback f) {
    switch (f) {
    case Fallback::none: return "";
    case Fallback::no_map: return "no_map";
    case Fallback::few_matches: return "few_matches";
    case Fallback::residual: return "residual";
    case Fallback::jump_along: return "jump_along";
    case Fallback::jump_across: return "jump_across";
    case Fallback::lane_unconfirmed: return "lane_unconfirmed";
    case Fallback::map_disagrees: return "map_disagrees";
    case Fallback::no_fix: return "no_fix";
    case Fallback::lane_from_gnss: return "lane_from_gnss";
    case Fallback::lane_from_lines: return "lane_from_lines";
    case Fallback::restriped: return "restriped";
    case Fallback::weak_off: return "weak_off";
    }
    return "";
}

std::string traj_header() {
    return "frame,time,lat,lon,heading,x,y,cov_xx,cov_xy,cov_yy,cov_tt,points,matched,residual_rms,iterations,range,weak_dir_x,"
           "weak_dir_y,weak_ratio,hypothesis,map_error,gnss_lat,gnss_lon,icp_used,fallback,gnss_fix,gnss_rejected,map_offset,unmapped_line";
}

std::string traj_line(const TrajRow& r) {
    char buf[600];
    std::snprintf(buf, sizeof buf, "%d,%.3f,%.9f,%.9f,%.6f,%.3f,%.3f,%.6g,%.6g,%.6g,%.6g,%d,%d,%.4f,%d,%.2f,%.4f,%.4f,%.5f,%d,%d,%.9f,%.9f,%d,%s,%d,%d,", r.frame,
                  r.time, r.lat, r.lon, r.heading, r.x, r.y, r.covariance(0, 0), r.covariance(0, 1), r.covariance(1, 1), r.covariance(2, 2),
                  r.points, r.matched, r.residual_rms, r.iterations, r.range, r.weak_direction.x(), r.weak_direction.y(), r.weak_ratio,
                  r.hypothesis, r.map_error ? 1 : 0, r.gnss_lat, r.gnss_lon, r.icp_used ? 1 : 0, to_string(r.fallback), r.gnss_fix ? 1 : 0,
                  r.gnss_rejected ? 1 : 0);
    std::string line = buf;
    if (std::isfinite(r.map_offset)) {
        std::snprintf(buf, sizeof buf, "%.3f", r.map_offset);
        line += buf;
    }
    line += ',';
    if (std::isfinite(r.unmapped_line)) {
        std::snprintf(buf, sizeof buf, "%.3f", r.unmapped_line);
        line += buf;
    }
    return line;
}

} // namespace lanemap::loc
