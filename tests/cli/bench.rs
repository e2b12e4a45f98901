//! `ssgi bench`: the quick profile's JSON.

use crate::common::tmp_dir;
use crate::{ok, ssgi};

#[test]
fn bench_quick_json() {
    let dir = tmp_dir("cli_bench");
    let out = dir.join("bench.json");
    let text = ok(&["bench", "--quick", "--json", "--out", out.to_str().unwrap()]);
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let scenes = v["scenes"].as_array().unwrap();
    assert_eq!(scenes.len(), 2);
    for s in scenes {
        assert!(s["ao"][0]["rays_per_second"].as_f64().unwrap() > 0.0);
        // Any-hit and closest-hit rates on the same rays, which hit as often.
        let rays = &s["rays"];
        assert!(rays["rays"].as_u64().unwrap() > 1000, "{rays}");
        assert!(rays["any_hit_per_second"].as_f64().unwrap() > 0.0, "{rays}");
        assert!(
            rays["closest_hit_per_second"].as_f64().unwrap() > 0.0,
            "{rays}"
        );
        let hit = rays["hit_fraction"].as_f64().unwrap();
        assert!(hit > 0.0 && hit < 1.0, "{rays}");
        // And on the GPU (the test environment has an adapter).
        let gpu = &s["gpu_rays"];
        for key in ["any_hit_per_second", "closest_hit_per_second"] {
            assert!(gpu[key].as_f64().unwrap() > 0.0, "{gpu}");
        }
        assert!(s["bvh_build_ms"].as_f64().unwrap() > 0.0);
        let rows = s["techniques"].as_array().unwrap();
        let row = |name: &str| {
            rows.iter()
                .find(|r| r["technique"] == name)
                .unwrap_or_else(|| panic!("bench lacks {name}"))
        };
        // Multi-resolution splatting and its baseline, with their VPL counts and settings.
        for name in ["rsm-multires", "rsm-shoot cutoff=0"] {
            assert!(row(name)["vpls"].as_u64().unwrap() > 0, "{name}");
            assert!(row(name)["settings"].as_str().unwrap().contains("stride"));
        }
        assert_eq!(
            row("rsm-multires")["vpls"],
            row("rsm-shoot cutoff=0")["vpls"]
        );
        assert!(row("ssao")["vpls"].is_null());
        assert!(s["full_splat_over_multires"][0].as_f64().unwrap() > 0.0);
        // The motion vectors and the accumulation stage, CPU and GPU, and a sequence's truth
        // per frame (the BVH build and the AO truth at R = 0.5 m, both above).
        let t = &s["temporal"];
        for key in ["reproject_cpu_ms", "accumulate_cpu_ms"] {
            assert!(t[key].as_f64().unwrap() > 0.0, "{t}");
        }
        for key in ["reproject_gpu", "accumulate_gpu"] {
            assert!(t[key]["ms"].as_f64().unwrap() > 0.0, "{t}");
        }
        let per_frame = s["sequence_truth_ms_per_frame"].as_f64().unwrap();
        let parts =
            s["bvh_build_ms"].as_f64().unwrap() + 1e3 * s["ao"][0]["seconds"].as_f64().unwrap();
        assert!(
            (per_frame - parts).abs() < 1e-6 * parts,
            "{per_frame} vs {parts}"
        );
    }
    assert!(v["machine"]["cpu"].as_str().is_some_and(|c| !c.is_empty()));
    assert!(out.is_file());
    assert_eq!(v["profile"], "quick");
    assert!(v["ray_anchor"].as_str().unwrap().contains("Embree"));
    // It says what it will measure and how long that takes, then each item as it goes (a line
    // each where stderr is not a terminal, as here).
    let o = ssgi(&["bench", "--profile", "quick", "--json"]);
    assert!(o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    let first = err
        .lines()
        .find(|l| l.starts_with("ssgi bench"))
        .unwrap_or("");
    assert!(
        first.contains("256×192")
            && first.contains("15-30 s on 2 cores")
            && first.contains("--profile full"),
        "{err}"
    );
    let steps: Vec<&str> = err.lines().filter(|l| l.starts_with("bench [")).collect();
    assert!(steps.len() > 20, "{err}");
    assert!(steps.iter().any(|l| l.contains("courtyard: gtao")), "{err}");
    assert!(
        steps
            .last()
            .unwrap()
            .contains(&format!("/{}]", steps.len())),
        "{err}"
    );
    // --quick and --profile are one choice.
    let o = ssgi(&["bench", "--quick", "--profile", "full"]);
    assert!(!o.status.success());
}
