//! Round trips as a property: every valid random carton written as CF2, DXF and FOLD reads back
//! to the same panels, creases and plan (count and blocked folds).

use cartonfold::Format;
use cartonfold::PlanOptions;
use cartonfold::{plan, Carton};

use crate::gen;

#[test]
fn random_cartons_read_back_from_every_dieline_format_to_the_same_plan() {
    let mut rng = gen::Rng::new(2026);
    let options = PlanOptions { top: 5, ..PlanOptions::default() };
    let (mut cartons, mut planned) = (0, 0);
    for _ in 0..150 {
        let spec = gen::random_carton(&mut rng, 7);
        let Ok(original) = Carton::from_spec(spec.clone()) else { continue };
        cartons += 1;
        let reference = plan(&original, &options);
        for format in [Format::Cf2, Format::Dxf, Format::Fold] {
            let back = gen::round_trip(&spec, format).unwrap_or_else(|why| {
                panic!("{why}\n{}", serde_json::to_string(&spec).unwrap());
            });
            if let Ok(reference) = &reference {
                let got = plan(&back, &options).unwrap();
                assert_eq!(
                    got.count,
                    reference.count,
                    "{format:?}: {}",
                    serde_json::to_string(&spec).unwrap()
                );
                assert_eq!(got.blocked.len(), reference.blocked.len(), "{format:?}");
                planned += 1;
            }
        }
    }
    // The generator makes valid cartons, and most plan within the default budget.
    assert!(cartons >= 140 && planned >= 300, "{cartons} cartons, {planned} plans compared");
}
