#pragma once

#include <Eigen/Core>
#include <functional>
#include <optional>

#include "sim/physics/ball_flight.h"
#include "sim/physics/bat_swing.h"

namespace lego {

// Separation of a ball from a bat: the distance from the ball's centre to the
// closest point of the bat's axis segment, less the sum of the ball's radius and
// the bat's radius at that point. Negative when they overlap.
struct BallBatGap {
  double gap_m = 0;       // distance_m - (ball radius + bat radius at s)
  double distance_m = 0;  // ball centre to the closest axis point
  double s = 0;           // that point's fraction of the bat's length (0 knob .. 1 tip)
};

// The gap for a ball of `ball_radius_m` centred at `ball_m` and the bat `bat`;
// exact (closed-form projection onto the segment, clamped to its ends).
BallBatGap BallBatGapAt(const Eigen::Vector3d& ball_m, double ball_radius_m, const BatState& bat);

// How finely contact is searched for.
struct ContactSearchOptions {
  double scan_step_s = 2e-4;       // sampling step of the scan
  double time_tolerance_s = 1e-9;  // bisection tolerance on the contact time
  // Between two samples whose gaps are both positive but one is below this
  // closing-speed bound times the step, the gap's minimum is searched for
  // (golden section), so a grazing touch between samples is not missed.
  double max_closing_speed_m_s = 120;

  // Throws InputError naming the field unless scan_step_s in (0, 0.01],
  // time_tolerance_s in (0, scan_step_s], max_closing_speed_m_s > 0.
  void Check() const;
};

// The bat's motion: its state at any scene time.
using BatMotionFn = std::function<BatState(double)>;

// The first touch of a ball and a bat.
struct BatBallContact {
  double time_s = 0;                                            // first time the gap is <= 0
  double s = 0;                                                 // contact point along the bat
  double bat_radius_m = 0;                                      // bat radius there
  Eigen::Vector3d ball_m = Eigen::Vector3d::Zero();             // ball centre at time_s
  Eigen::Vector3d axis_point_m = Eigen::Vector3d::Zero();       // closest bat-axis point
  Eigen::Vector3d normal = Eigen::Vector3d::UnitY();            // unit, axis point -> ball centre
  Eigen::Vector3d ball_velocity_m_s = Eigen::Vector3d::Zero();  // the pitch's, at time_s
  Eigen::Vector3d bat_velocity_m_s = Eigen::Vector3d::Zero();   // of the bat's axis point
};

// Searches [t_begin, t_end] (clipped to the pitch's flight) for the first time
// the pitch's ball and the bat overlap (BallBatGapAt(...).gap_m <= 0; the ball
// radius is pitch.options().ball_radius_m): samples every scan_step_s,
// refines near-touches between samples by golden-section minimisation, then
// bisects the first sign change to time_tolerance_s. Returns nullopt when the
// gap stays positive (the ball and the bat never meet in 3D). The bat's
// velocity is the central difference of `bat` over ±1e-6 s. Throws InputError
// on invalid options.
std::optional<BatBallContact> FindBatBallContact(const BallFlight& pitch, const BatMotionFn& bat,
                                                 double t_begin, double t_end,
                                                 const ContactSearchOptions& options = {});

// The smallest gap between the pitch's ball and the bat over [t_begin, t_end]
// (clipped to the flight): sampled every options.scan_step_s, each sampled
// minimum refined by golden-section search between its neighbours. `time_s`
// (optional) receives when it occurs. Throws InputError on invalid options;
// returns +infinity for an empty interval.
double MinimumBallBatGap(const BallFlight& pitch, const BatMotionFn& bat, double t_begin,
                         double t_end, const ContactSearchOptions& options = {},
                         double* time_s = nullptr);

// The ball-bat collision model and the batted ball's flight settings.
struct BattedBallOptions {
  // Collision efficiency q (ball-frame exit speed / incoming relative speed
  // along the line of centres; includes the bat's recoil): q = sweet-spot value
  // minus falloff * (distance from the sweet spot along the bat)², never below
  // min_efficiency. Nathan: q ≈ 0.2 at the sweet spot of a wood bat.
  double sweet_spot_efficiency = 0.20;
  double efficiency_falloff_per_m2 = 3.0;
  double min_efficiency = 0.02;
  // Share of the contact point's slip that friction removes (1 = the ball
  // leaves rolling on the bat, 0 = frictionless). It sets the spin and part of
  // the launch angle of an off-centre hit.
  double friction_share = 0.5;
  // The batted ball's flight (drag, Magnus, mass and radius are the pitch's).
  double flight_time_step_s = 5e-4;
  double flight_max_duration_s = 8.0;
  double flight_stop_below_y_m = -150.0;

  // Throws InputError naming the field unless the efficiencies are finite with
  // 0 <= min_efficiency <= sweet_spot_efficiency <= 1, falloff >= 0,
  // friction_share in [0, 1], flight_time_step_s in (0, 0.01],
  // flight_max_duration_s in (0, 60], flight_stop_below_y_m finite.
  void Check() const;
};

// q at fraction s of the bat (see BattedBallOptions).
double CollisionEfficiencyAt(double s, const BattedBallOptions& options);

// The 1D collision along the line of centres: the ball's velocity after the
// collision, bat_speed + q (bat_speed - ball_speed), with both speeds signed
// along the same line (a pitch coming at the bat is negative). E.g. bat 30 m/s,
// ball -40 m/s, q = 0.2 gives 44 m/s.
double ExitSpeedAlongNormal(double bat_speed_m_s, double ball_speed_m_s, double q);

// The ball just after the collision.
struct BatBallExit {
  Eigen::Vector3d velocity_m_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d spin_rad_s = Eigen::Vector3d::Zero();
  double efficiency = 0;  // q used
  double exit_speed_mph = 0;
  double launch_angle_deg = 0;  // above horizontal
  double spray_angle_deg = 0;   // horizontal angle from +y (centre field) toward +x (first base)
  bool fair = false;            // |spray_angle_deg| <= 45 (inside the foul lines)
};

// Collision at `contact` of a ball of radius `ball_radius_m` spinning at
// `pitch_spin_rad_s`: in the bat point's frame the normal component of the
// relative velocity u_n becomes -q u_n (q from CollisionEfficiencyAt; no change
// when the two are already separating), and friction removes friction_share of
// the contact point's slip as for a rolling sphere (velocity change -2/7, spin
// change 5/7 of it over the radius), which gives backspin to an undercut ball
// and topspin to an overcut one. Launch and spray angles are those of the exit
// velocity.
BatBallExit ComputeBatBallExit(const BatBallContact& contact,
                               const Eigen::Vector3d& pitch_spin_rad_s, double ball_radius_m,
                               const BattedBallOptions& options);

// A batted ball: where it was hit, how it left the bat, and its flight.
struct BattedBall {
  BatBallContact contact;
  BatBallExit exit;
  BallFlight flight;  // from contact.time_s at contact.ball_m with exit velocity and spin
};

// Hits `pitch` at `contact`: ComputeBatBallExit with the pitch's spin and ball
// radius, then BallFlight::Integrate from the contact (the pitch's air density,
// drag/Magnus switches, mass and radius; the flight settings of `options`).
// The ball flies until it lands (no bounce), passes flight_stop_below_y_m or
// flight_max_duration_s. Throws InputError on invalid options.
BattedBall HitBall(const BatBallContact& contact, const BallFlight& pitch,
                   const BattedBallOptions& options = {});

}  // namespace lego
