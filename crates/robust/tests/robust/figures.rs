//! The report directory's figures: PNG files that decode, have something drawn in every
//! design's colour, and are linked from report.md; and the Nyquist figure's geometry, the
//! curve of each design's worst loop touching the disk it must avoid at the disk margin's
//! frequency and nowhere entering it.

use crate::common::{setup, sweep};
use controller::Kind;
use robust::RobustReport;
use robust::figures::{FigureInputs, exclusion_disk, loop_transfer, nyquist_points, worst_loop};
use robust::loops::design_loop;
use robust::margins::design_margins;
use study::compare::Shard;

/// The pixels of a PNG, and its size.
fn decode(path: &std::path::Path) -> (u32, u32, Vec<[u8; 3]>) {
    let file = std::fs::File::open(path).expect("the PNG file");
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .expect("a PNG header");
    let (w, h) = (reader.info().width, reader.info().height);
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let frame = reader.next_frame(&mut buf).expect("decodes");
    let channels = frame.color_type.samples();
    let px = buf[..frame.buffer_size()]
        .chunks(channels)
        .map(|p| [p[0], p[1], p[2]])
        .collect();
    (w, h, px)
}

/// How many pixels are within 12 per channel of `rgb`.
fn near(px: &[[u8; 3]], rgb: [u8; 3]) -> usize {
    px.iter()
        .filter(|p| (0..3).all(|i| p[i].abs_diff(rgb[i]) <= 12))
        .count()
}

#[test]
fn the_report_directory_has_every_figure_linked_and_drawn() {
    let s = sweep(6, 3.0);
    let p = s.prepare().expect("prepare");
    let results = robust::run::run(
        &s,
        &p,
        Shard { index: 0, count: 1 },
        2,
        std::path::Path::new("unused"),
        &|_, _| {},
    )
    .expect("run");
    let report = RobustReport::new(&s, &p, &results).expect("report");
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("robust-report");
    let _ = std::fs::remove_dir_all(&dir);
    let inputs = FigureInputs::new(&p, &results).expect("loops");
    let written =
        robust::table::write_dir(&dir, &report, &inputs, "helirig robust (test)").expect("written");
    let stems: Vec<&str> = written.iter().map(|f| f.stem.as_str()).collect();
    assert_eq!(stems, ["margins", "nyquist-worst-loops", "sweep-spread"]);
    let md = std::fs::read_to_string(dir.join("report.md")).expect("report.md");
    assert!(dir.join("report.json").is_file());
    let red = [214, 39, 40];
    for stem in stems {
        let png = dir.join("figures").join(format!("{stem}.png"));
        assert!(
            md.contains(&format!("](figures/{stem}.png)")),
            "{stem} not linked"
        );
        assert!(
            md.contains(&format!("](figures/{stem}.svg)")),
            "{stem}.svg not linked"
        );
        let svg = std::fs::read_to_string(dir.join("figures").join(format!("{stem}.svg")))
            .expect("the SVG");
        assert!(svg.starts_with("<svg"), "{stem}.svg");
        let (w, h, px) = decode(&png);
        assert!(w >= 800 && h >= 500, "{stem}: {w}×{h}");
        let drawn = px.iter().filter(|p| p.iter().any(|v| *v < 200)).count();
        assert!(
            drawn > px.len() / 50,
            "{stem}: {drawn} of {} pixels drawn",
            px.len()
        );
        // Each design has its bars, dots or curve, in its colour.
        for k in Kind::ALL {
            let n = near(&px, k.display_rgb());
            assert!(n > 200, "{stem}: {n} pixels of {k}'s colour");
        }
        if stem == "nyquist-worst-loops" {
            assert!(near(&px, red) > 2000, "the disks to avoid are drawn in red");
        }
    }
}

#[test]
fn each_worst_loop_touches_its_disk_at_the_margin_frequency_and_never_enters_it() {
    let s = setup();
    for kind in Kind::ALL {
        let m = design_margins(&s, kind, 0.0).expect("margins");
        let lp = design_loop(&s, kind, &s.design(kind).expect("design").form).expect("loop");
        let (side, l) = worst_loop(&m).expect("a worst loop");
        for other in m.input.loops.iter().chain(&m.output.loops) {
            assert!(
                l.disk.alpha <= other.disk.alpha,
                "{kind}: not the worst loop"
            );
        }
        let (c, r) = exclusion_disk(&l.disk).expect("a bounded disk");
        // σ = 0: the disk of the L plane spans [−g_max, −g_min], the balanced disk's closed
        // form (g_min = (2 − α)/(2 + α)).
        let g_min = (2.0 - l.disk.alpha) / (2.0 + l.disk.alpha);
        assert!((c + r - (-g_min)).abs() < 1e-12 && (c - r - (-1.0 / g_min)).abs() < 1e-9);
        let tf = loop_transfer(&lp, side, l.channel).expect("L_j");
        let curve = nyquist_points(kind, &tf).expect("curve");
        assert!(curve.len() > 500, "{kind}: {} points", curve.len());
        let inside = curve
            .iter()
            .map(|(w, z)| (w, ((z.re - c).hypot(z.im) - r) / r))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .expect("points");
        assert!(
            inside.1 > -1e-9,
            "{kind}: L enters the disk at {} rad/s by {}",
            inside.0,
            inside.1
        );
        let z = lti::margins::frequency_response(&tf, l.disk.frequency_rad_s).expect("L(ω_d)");
        let z = z[(0, 0)];
        let off = ((z.re - c).hypot(z.im) - r) / r;
        assert!(
            off.abs() < 1e-6,
            "{kind}: L(ω_d) is {off} off the disk's edge"
        );
    }
}
