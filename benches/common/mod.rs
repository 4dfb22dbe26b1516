//! What the criterion benches and the instruction-count workloads share:
//! the rotor of `single_hover_40`, its floor's recorded inputs and the
//! separations of the sweeps.

use coax_bemt::SolverSettings;
use coax_bemt::inflow::isolated_coefficients;
use coax_bemt::models::{
    Chord, CoaxialRotor, LinearPolar, PrandtlTipLoss, RotorGeometry, RotorModel, RotorSpec, StationSetup,
    Twist,
};
use coax_bemt::traits::kernels::LANES;
use coax_bemt::traits::{
    CoaxialCoupling, Polar, StationCoefficients, TipLoss, TipLossInput, WakeContraction,
};
use coax_bemt::wake::Landgrebe;
use std::cell::RefCell;

/// The built-in Ramasamy pair (50 stations a rotor) with another coupling
/// model.
pub fn ramasamy_with<C: CoaxialCoupling<f64>>(
    coupling: C,
) -> CoaxialRotor<f64, LinearPolar<f64>, PrandtlTipLoss, Landgrebe<f64>, C> {
    let paper = coax_bemt::cases::ramasamy::<f64>(50).unwrap();
    CoaxialRotor::new(paper.upper, paper.lower, Landgrebe::default(), coupling, 0.78).unwrap()
}

/// One cold trim of `pair` at C_T 0.014, Z/d 0.25 in hover (its upper
/// rotor's C_T).
pub fn cold_trim<P: Polar<f64> + Clone, W: WakeContraction<f64>, C: CoaxialCoupling<f64>>(
    pair: &CoaxialRotor<f64, P, PrandtlTipLoss, W, C>,
    settings: &SolverSettings<f64>,
) -> f64 {
    pair.trim(std::hint::black_box(0.014), 0.25, 0.0, settings)
        .unwrap()
        .solution
        .upper
        .ct
}

/// The rotor of `single_hover_40`, with tip-loss model `tip`.
pub fn hover_rotor<L: TipLoss<f64>>(tip: L) -> RotorModel<f64, LinearPolar<f64>, L> {
    RotorModel::new(
        RotorGeometry::new(RotorSpec {
            blades: 2,
            root_cutout: 0.1,
            tip_radius: 1.0,
            chord: Chord::Constant(0.08),
            twist: Twist::Linear(0.0),
            stations: 40,
        })
        .unwrap(),
        LinearPolar {
            lift_slope: 5.73,
            drag: [0.011, 0.0, 0.0],
        },
        tip,
    )
}

/// `n` separations evenly from `lo` to `hi`.
pub fn separations(n: usize, lo: f64, hi: f64) -> Vec<f64> {
    (0..n)
        .map(|i| lo + (hi - lo) * i as f64 / (n - 1) as f64)
        .collect()
}

/// A tip-loss model that records every input it is asked for.
struct Recording(RefCell<Vec<TipLossInput<f64>>>);

impl TipLoss<f64> for Recording {
    fn factor(&self, input: &TipLossInput<f64>) -> f64 {
        self.0.borrow_mut().push(*input);
        PrandtlTipLoss.factor(input)
    }
}

/// The floor under `single_hover_40`: the tip-loss inputs its solve asks
/// for (recorded from it), and what the floor benches replay from them.
pub struct HoverFloor {
    /// Every tip-loss input of one solve, in order.
    #[allow(dead_code)] // read by the criterion benches, not the workloads
    pub inputs: Vec<TipLossInput<f64>>,
    /// The same inputs in batches of `LANES`, as a lockstep round hands
    /// them to the model (`TipLoss::factor_lanes`), every lane active.
    pub batches: Vec<([TipLossInput<f64>; LANES], [bool; LANES])>,
    /// Prandtl's exponents f of the loaded inputs (e^{-f}, then acos).
    #[allow(dead_code)] // read by the criterion benches, not the workloads
    pub exponents: Vec<f64>,
    /// The station and its tip-loss factor of every loaded input, for the
    /// closed-form roots.
    pub roots: Vec<(StationSetup<f64>, f64)>,
    /// The isolated rotor's station coefficients in hover.
    pub coefficients: StationCoefficients<f64>,
}

impl HoverFloor {
    /// Records one `single_hover_40` solve's tip-loss inputs.
    pub fn recorded() -> Self {
        let recording = Recording(RefCell::new(Vec::new()));
        let rotor = hover_rotor(&recording);
        let theta = 8f64.to_radians();
        rotor
            .solve_isolated(theta, 0.0, &SolverSettings::default())
            .unwrap();
        let inputs = recording.0.take();
        let grid = rotor.grid();
        let loaded = || inputs.iter().filter(|i| i.inflow != 0.0);
        let roots = loaded()
            .map(|i| {
                let station = grid.r.iter().position(|r| *r == i.r).unwrap();
                (grid.station_setup(station, theta), PrandtlTipLoss.factor(i))
            })
            .collect();
        let exponents = loaded()
            .map(|i| 0.5 * i.blades * (i.tip_radius - i.r) / i.inflow.abs())
            .collect();
        let batches = inputs
            .chunks(LANES)
            .map(|c| {
                let mut lanes = [c[0]; LANES];
                lanes[..c.len()].copy_from_slice(c);
                (lanes, std::array::from_fn(|k| k < c.len()))
            })
            .collect();
        Self {
            inputs,
            batches,
            exponents,
            roots,
            coefficients: isolated_coefficients(0.0),
        }
    }
}

/// The fixed pitch of the speed-trim benches: both rotors at the mean of
/// the collectives that trim `pair` by pitch at C_T 0.014, Z/d 0.25, so
/// that the speed trim to the same thrust must find a speed ratio ≠ 1.
#[allow(dead_code)] // used by some of the bench binaries
pub fn speed_trim_pitch<P, W, C>(
    pair: &coax_bemt::models::CoaxialRotor<f64, P, PrandtlTipLoss, W, C>,
) -> [f64; 2]
where
    P: coax_bemt::traits::Polar<f64> + Clone,
    W: coax_bemt::traits::WakeContraction<f64>,
    C: coax_bemt::traits::CoaxialCoupling<f64>,
{
    let t = pair.trim(0.014, 0.25, 0.0, &SolverSettings::default()).unwrap();
    let mean_deg = 0.5 * (t.solution.upper.collective_deg + t.solution.lower.collective_deg);
    [mean_deg.to_radians(); 2]
}
