//! Benchmark of the mitigation study (`cargo bench --bench mitigate`): the fast mode's cost per
//! track measure (the baseline's equivalent roughness through stage 3 with the measure's track)
//! against one full run of the chain (fresh chain); target ≤ 1 run per measure (issue 23). The
//! full mode is shown beside it. Minimum wall times are the figures to compare on a shared machine.

use crossvib::chain::Chain;
use crossvib::scenario::Scenario;
use crossvib::study::mitigate::{self, Measure, Mode};

mod common;
use common::min_ms;

fn main() {
    let base = Scenario::default();
    let full_run = min_ms(5, || Chain::default().run(&base, &mut |_| {}).expect("run"));
    println!("{:<52} min {full_run:8.2} ms", "full run (fresh chain)");
    let baseline = Chain::default().run(&base, &mut |_| {}).expect("baseline");
    let measures: Vec<Measure> = ["soft_usp", "ubm", "soft_rail_pads"].iter().map(|k| mitigate::preset(k).expect("preset").measure()).collect();
    let n = measures.len() as f64;
    for mode in [Mode::Fast, Mode::Full] {
        let t = min_ms(3, || mitigate::run_against(&mut Chain::default(), &baseline, &measures, mode, "fta_lv_max_vdb").expect("study"));
        println!("{:<52} min {:8.2} ms per measure   {:.3} runs per measure", format!("{mode:?} mode, 3 track measures"), t / n, t / n / full_run);
        if mode == Mode::Fast {
            println!("{:<52} target <= 1 run per measure: {}", "", if t / n <= full_run { "met" } else { "NOT met" });
        }
    }
}
