//! The lab page's files, written into every site as they are in `tools/lab/`.

pub const ASSETS: [(&str, &str); 4] = [
    ("index.html", include_str!("../../lab/index.html")),
    ("lab.js", include_str!("../../lab/lab.js")),
    ("metrics.js", include_str!("../../lab/metrics.js")),
    ("lab.css", include_str!("../../lab/lab.css")),
];
