//! Short explanations, written for a student, shown beside each stage: what it computes and what
//! to look for in its plots. Kept as data so the text can be reviewed (and tested) in one place.

/// The explanation of one stage.
pub struct Explanation {
    /// Stage key, as in `Results` (`geometry`, `contact`, `roughness`, `ground`).
    pub stage: &'static str,
    pub title: &'static str,
    /// The heading id of this stage in docs/model.md (see [`super::docs::heading_id`]).
    pub section: &'static str,
    /// What the stage computes, in paragraphs.
    pub computes: &'static [&'static str],
    /// Equations shown as display lines (plain text with Unicode).
    pub equations: &'static [(&'static str, &'static str)],
    /// What to look for in the plots.
    pub look_for: &'static [&'static str],
}

/// The four explanations, in chain order.
pub const STAGES: [Explanation; 4] = [
    Explanation {
        stage: "geometry",
        section: "geometry",
        title: "Geometry: where the wheel can touch",
        computes: &[
            "In a crossing the wheel must pass a gap: it rolls on the wing rail, which bends away from it, \
             until the nose of the crossing is wide enough to carry it. For every position x along the \
             track the contact search finds how far the wheel would have to drop to touch the wing rail, \
             and how far to touch the nose (the two gap functions).",
            "The wheel rests on whichever part is higher, so its path without any dynamics — the kinematic \
             trajectory — is the upper envelope of the two rail tops.",
        ],
        equations: &[],
        look_for: &[
            "The dip: the trajectory sinks as the wing rail falls away and rises again once the nose takes \
             over. The transfer point is where the two rail-top curves cross.",
            "A deeper or shorter dip, a lower nose tip, or a hollow-worn wheel whose false flange rides on \
             the wing rail all make the wheel land on the nose at a steeper angle: a harder impact in stage 1.",
        ],
    },
    Explanation {
        stage: "contact",
        section: "stage-1",
        title: "Stage 1: the impact, in the time domain",
        computes: &[
            "The vehicle (wheelset, primary suspension, bogie, car body) runs over the crossing at the \
             chosen speed. Under each wheelset the track is a small set of masses and springs that moves \
             with it — two rails, rail pads, a sleeper that can heave and roll, ballast — as in the seed's \
             VI-Rail model (Table 1).",
            "Each wheel touches its rail through a Hertz spring, F = C_H δ^1.5 while the wheel presses \
             into the rail (δ > 0) and F = 0 when it lifts off. This non-linearity is why this stage is \
             solved step by step in time.",
        ],
        equations: &[("Hertz contact", "F = C_H δ^{3/2} for δ > 0,  F = 0 otherwise")],
        look_for: &[
            "Before the crossing the force sits on the static wheel load P0 (dotted line).",
            "At the nose the force jumps to a sharp first peak (P1: the wheel and rail masses hit each \
             other through the contact spring), followed by a broader, lower second peak (P2: wheelset and \
             rail bouncing together on the track, near 60 Hz).",
            "A stretch at zero force means the wheel left the rail. Compare 80 and 160 km/h: the peak rises \
             with speed.",
        ],
    },
    Explanation {
        stage: "roughness",
        section: "stage-2",
        title: "Stage 2: equivalent roughness (seed eqs. 1–3)",
        computes: &[
            "The ground model of stage 3 is linear, so it cannot take the non-linear impact directly. \
             Instead we ask: what unevenness (roughness) on a smooth rail would make a linear model of the \
             same wheel and track produce the same contact force? That unevenness is the equivalent roughness.",
            "The receptances R (displacement per unit force, m/N) of the rail, the wheel and the \
             linearised contact spring are 2×2 matrices over the two rails (eq. 2). Eq. (1) gives the \
             contact forces F0 for a unit roughness on rail 1; eq. (3) divides the spectrum of the real \
             force from stage 1 by it. The other rail is taken as smooth (u2 = 0).",
        ],
        equations: &[
            ("eq. (1)", "F0(ω) = [R_R(ω) + R_W(ω) + R_C(ω)]⁻¹ u0,   u0 = [1 0]ᵀ"),
            ("eq. (2)", "R_i(ω) = [[R_i,11  R_i,12], [R_i,21  R_i,22]],   i = R (rail), W (wheel), C (contact)"),
            ("eq. (3)", "u1(ω) = F_N,1(ω) / F0,1(ω),   u2 = 0"),
        ],
        look_for: &[
            "Receptances (the seed's Fig. 3a): the wheel behaves like a mass, so |R_W| falls steeply with \
             frequency; the track is spring-like at low frequency (|R_R| nearly flat) and softens near its \
             resonances; the contact spring |R_C| = 1/k_H is flat. Where |R_W| meets |R_R| the wheel and the \
             track are equally compliant: the coupled system resonates there (P2, near 60 Hz), and |F0,1| peaks.",
            "Changing the ballast stiffness changes the rail receptance clearly, but the force and the \
             equivalent roughness hardly change: the impact is governed by the contact (seed Fig. 3).",
            "The roughness is shown in one-third-octave wavelength bands; a wavelength λ becomes the \
             frequency f = v/λ at speed v, so the same roughness excites higher frequencies at higher speed.",
        ],
    },
    Explanation {
        stage: "ground",
        section: "stage-3",
        title: "Stage 3 — the result: ground vibration at the receiver",
        computes: &[
            "The equivalent roughness now drives a linear model of the train on a track lying on layered \
             ground, solved in the wavenumber–frequency domain (the seed uses MOTIV): this gives the \
             dynamic part of the response.",
            "The axle loads themselves bend the track and the ground as they pass, even on a perfectly \
             smooth rail: the quasi-static part. Both are evaluated as vertical velocity on the ground \
             surface at the receiver and summed per one-third-octave band.",
        ],
        equations: &[("velocity level", "L_v = 10 log10( v_rms² / v_ref² )  per band")],
        look_for: &[
            "The quasi-static part dominates the lowest bands and grows with speed (seed Fig. 4b).",
            "The dynamic part dominates above roughly 10–16 Hz, with a hump near the P2 resonance (~60 Hz); \
             this is where speed, wheel wear and crossing design change the level (seed Fig. 4).",
            "Switch the reference on the axis: 1e-9 m/s (European research), 5e-8 m/s (German practice) or \
             VdB re 1 µin/s (US FTA). These are free-field ground levels, not levels inside a building.",
        ],
    },
];

/// What an uncertainty study's P5–P95 band means (`computes`) and what it does not
/// (`look_for`), for the uncertainty panel.
pub const UNCERTAINTY: Explanation = Explanation {
    stage: "uncertainty",
    section: "uncertainty-and-sensitivity-studies-src-study",
    title: "What a P5–P95 band means, and what it does not",
    computes: &[
        "Each run of the study is the same model with the varied inputs drawn afresh from the ranges \
         you gave. P50 is the median of the runs; P5 and P95 are the levels that 5 % and 95 % of the runs \
         stay below, so 90 % of the runs lie inside the shaded band. If your ranges describe what you \
         really do not know about the crossing, the prediction lies in the band with about 90 % probability.",
        "Two predictions (say 80 and 160 km/h) differ by more than this uncertainty where their bands do \
         not overlap. Where they overlap, the difference between the two single-run curves could come \
         from the wheelset's position or the wear alone.",
        "The force and roughness charts show the same spread earlier in the chain: the dynamic contact \
         force on the crossing rail per one-third-octave band (stage 1's output, as stage 2 reads it) and \
         the equivalent roughness per wavelength band (stage 2). Following a band down the chain shows \
         where the spread comes from: the wheelset's position and the nose geometry widen the force band \
         already, while the top soil layer (with the default moving-track receptance of stage 2) leaves \
         the force alone and widens only the ground band.",
        "The ranking says which input moves the result most: the Sobol total index S_Ti is the share of \
         the variance that input i causes, alone (S_i) or together with others; Morris μ* (used when \
         there are few runs) is the mean size of the change one input makes, in the output's unit.",
    ],
    equations: &[],
    look_for: &[
        "Not a confidence interval against reality: the model's own approximations (the seed's \
         simplifications, listed in the model description) are not in the band, and a measurement may \
         lie outside it.",
        "Only the inputs you vary count: everything else is held at the scenario's value, and inputs are \
         drawn independently, without correlations between them.",
        "It is only as good as the ranges: a range twice as wide gives a wider band; P5–P95 of \
         uniform ±5 mm is not the same as of a normal with SD 5 mm.",
        "With few runs P5 and P95 are themselves uncertain (by about half a standard deviation of the \
         output at 20 runs, 0.15 at 200): run more samples before reading small differences, and the \
         same seed gives the same numbers (also with `crossvib uncertainty`).",
        "The roughness's wavelength bands are those whose frequency v/λ lies in stage 2's range, so they \
         move with the speed: when the speed varies, a band at either end holds only the runs that have \
         it. Dotted P50 markers show bands that stage 2 flagged as unreliable in some runs.",
        "A band per one-third-octave band is not a band for the overall level: the P95 curve is not one \
         run, and its bands may come from different runs.",
    ],
};

/// The explanation of a stage by its key.
pub fn for_stage(stage: &str) -> Option<&'static Explanation> {
    STAGES.iter().find(|e| e.stage == stage)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_stage_is_explained_and_stage_2_shows_eqs_1_to_3() {
        for s in ["geometry", "contact", "roughness", "ground"] {
            let e = for_stage(s).unwrap();
            assert!(!e.computes.is_empty() && !e.look_for.is_empty());
        }
        let r = for_stage("roughness").unwrap();
        let labels: Vec<&str> = r.equations.iter().map(|e| e.0).collect();
        assert_eq!(labels, ["eq. (1)", "eq. (2)", "eq. (3)"]);
        // Each stage links to its section of the model description.
        let model = crate::web::docs::render(crate::web::docs::find("model").unwrap().markdown);
        for e in STAGES.iter().chain([&UNCERTAINTY]) {
            assert!(model.contains(&format!("id=\"{}\"", e.section)), "{}: no section {}", e.stage, e.section);
        }
    }
}

/// The Map card's text for students: why the level falls with distance, and why the two sides of
/// the track differ. (term, explanation)
pub const MAP_TEXT: &[(&str, &str)] = &[
    (
        "Geometric spreading",
        "Most of the energy that reaches a receiver a few metres away travels as a Rayleigh (surface) wave. \
         It spreads over a ring, not a sphere, so its amplitude falls as r^-1/2: −3 dB per doubling of distance. \
         Body waves spread over a hemisphere (r^-1 at the surface, and faster), so they matter only close to the track.",
    ),
    (
        "Material damping",
        "The soil turns part of the wave's energy into heat. With a loss factor η and wave speed c the amplitude \
         also falls as e^{−ωηr/(2c)}: the loss grows with frequency and distance, so the high bands die out first \
         and far away only the low bands remain. Choose a band above to see it: the 80 Hz map shrinks much faster than the 10 Hz one.",
    ),
    (
        "The soil's layering",
        "A soft layer over a stiffer halfspace guides the waves: below the layer's cut-on frequency (about c_s/(4h)) \
         little propagates in the layer and the field decays faster; above it the layer carries the energy. The distance \
         curve therefore bends where the dominant band changes, and two soils with the same top layer can differ far away.",
    ),
    (
        "Why the two sides differ",
        "The impact acts on the crossing rail, 0.75 m off the centre line. The track answers in heave (both rails \
         together) and in roll (one up, one down); the roll's field adds to the heave's on one side and subtracts on \
         the other. The two arrive with phases that change with frequency and distance, so which side is louder changes \
         from band to band: on the reference case the bands agree within 0.3 dB below 10 Hz (long waves see the two \
         rails as one) and differ by up to about 4 dB, either way, at 80–125 Hz. The moving axle loads (the \
         quasi-static part) give the same field on both sides.",
    ),
    (
        "Hatched points",
        "Far from the track the high bands are many orders below the near field, and the numerical integration's error \
         does not shrink with them. Where the estimated error of a band exceeds about ±2 dB (and, for the overall level, \
         where such a band is within 10 dB of the top band) the point is hatched: read its level as uncertain.",
    ),
    (
        "The grey FTA curves",
        "The US FTA's general assessment (2018 manual, §6.4) predicts L_V, the loudest 1 s RMS velocity, from two \
         empirical base curves fitted to measurements of well-maintained lines 10–300 ft (3–91 m) away: one for \
         locomotive-hauled trains (dashed), one for rapid transit and light rail (dotted). They are drawn at the \
         train's speed (+20 log10 of the speed over 50 mph) with the manual's +10 dB for special trackwork within \
         100 ft of the crossing (+5 dB to 200 ft): the step in the curves. Choose the FTA L_V metric to compare like \
         with like; beside the overall level they are converted to its reference, but that level is an average over \
         the passage, not its loudest second. The model describes one crossing and one soil; the curves a spread of \
         lines and soils: a difference of several dB is expected, and the slope is the more telling comparison.",
    ),
];
