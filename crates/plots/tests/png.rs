//! A figure written as PNG is a valid PNG of the stated size with something drawn on it, and
//! the SVG twin is an SVG of the same size with the labels as text.

use plots::{Figure, HLine, Panel, Rgb, Series};

fn figure() -> Figure {
    let mut p = Panel::new("a sine", "time t [s]", "u [ft/s]");
    let pts: Vec<(f64, f64)> = (0..200)
        .map(|i| (i as f64 * 0.05, (i as f64 * 0.05).sin()))
        .collect();
    p.series.push(Series::line("sin t", Rgb(40, 90, 200), pts));
    p.hlines.push(HLine {
        y: 0.8,
        name: "limit".into(),
        color: Rgb(200, 40, 40),
    });
    Figure {
        title: "test figure".into(),
        columns: 2,
        panels: vec![p.clone(), p],
        size_px: (640, 360),
    }
}

#[test]
fn png_is_valid_and_of_the_stated_size() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("plots-png");
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("fig.png");
    plots::write_png(&figure(), &path).expect("written");
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(&path).expect("file"),
    ));
    let mut reader = decoder.read_info().expect("a PNG header");
    let info = reader.info();
    assert_eq!((info.width, info.height), (640, 360));
    let mut buf = vec![0; reader.output_buffer_size().expect("size")];
    let frame = reader.next_frame(&mut buf).expect("decodes");
    let pixels = &buf[..frame.buffer_size()];
    let channels = frame.color_type.samples();
    let not_white = pixels
        .chunks(channels)
        .filter(|px| px.iter().take(3).any(|v| *v < 200))
        .count();
    let red = pixels
        .chunks(channels)
        .filter(|px| px[0] > 150 && px[1] < 90 && px[2] < 90)
        .count();
    let total = pixels.len() / channels;
    assert!(
        not_white > total / 100,
        "{not_white} of {total} pixels drawn"
    );
    assert!(red > 100, "the red limit line is drawn ({red} pixels)");
}

#[test]
fn svg_has_the_size_and_the_labels() {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("plots-svg");
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("fig.svg");
    plots::write_svg(&figure(), &path).expect("written");
    let svg = std::fs::read_to_string(&path).expect("text");
    assert!(svg.starts_with("<svg"), "{}", &svg[..80.min(svg.len())]);
    assert!(svg.contains("width=\"640\"") && svg.contains("height=\"360\""));
    for label in ["time t [s]", "u [ft/s]", "limit", "test figure"] {
        assert!(svg.contains(label), "{label} missing");
    }
}

/// The pixels of `path` (a PNG): (width, height, RGB of each pixel).
fn pixels(path: &std::path::Path) -> (u32, u32, Vec<[u8; 3]>) {
    let decoder = png::Decoder::new(std::io::BufReader::new(
        std::fs::File::open(path).expect("file"),
    ));
    let mut reader = decoder.read_info().expect("a PNG header");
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

#[test]
fn bars_are_filled_and_a_fixed_range_cuts_them() {
    let blue = Rgb(20, 60, 220);
    let mut p = Panel::new("bars", "group", "height [-]");
    p.categories = vec!["a".into(), "b".into()];
    p.bars.push(plots::Bars {
        name: "blue bars".into(),
        color: blue,
        width: 0.4,
        bars: vec![(0.0, 1.0), (1.0, 10.0), (1.0, f64::INFINITY)],
    });
    p.y_range = Some((0.0, 2.0));
    let fig = Figure {
        title: "bars".into(),
        columns: 1,
        panels: vec![p],
        size_px: (400, 400),
    };
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("plots-bars");
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("bars.png");
    plots::write_png(&fig, &path).expect("written");
    let (w, h, px) = pixels(&path);
    let is_blue = |p: &[u8; 3]| p[2] > 180 && p[0] < 60 && p[1] < 100;
    let rows_with_blue = (0..h)
        .filter(|y| (0..w).any(|x| is_blue(&px[(y * w + x) as usize])))
        .count();
    // Bar b (10, cut at 2) fills the plotted height, bar a (1) half of it; the rows with blue
    // are the plotted height (about 3/4 of the figure) and never the title's or the x labels'.
    assert!(
        rows_with_blue > (h as usize) / 2 && rows_with_blue < (h as usize) * 9 / 10,
        "{rows_with_blue} of {h} rows have blue"
    );
    assert!(
        (0..w).all(|x| !is_blue(&px[x as usize])),
        "the cut bar reaches the top row"
    );
}
