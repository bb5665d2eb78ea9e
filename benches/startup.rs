use std::path::Path;
use std::time::Instant;

use vifs_master::run::{Observer, Options, Unpacked, simulate_observed};

struct Started(Option<Instant>);
impl Observer for Started {
    fn start(&mut self, _: &[String]) -> Result<(), String> {
        self.0 = Some(Instant::now());
        Err("stop".into())
    }
    fn observe(&mut self, _: f64, _: &[f64]) -> Result<(), String> {
        Ok(())
    }
}

fn main() {
    let package = Path::new(env!("CARGO_MANIFEST_DIR")).join("target/ssp/tunnel.ssp");
    let tmp = std::env::temp_dir();
    for _ in 0..5 {
        let t = Instant::now();
        let p = vifs_master::ssp::Package::open(&package).unwrap();
        let open = t.elapsed().as_secs_f64() * 1e3;
        drop(p);
        let t = Instant::now();
        let u = std::sync::Arc::new(Unpacked::new(&package, &tmp).unwrap());
        let unpack = t.elapsed().as_secs_f64() * 1e3;
        let mut s = Started(None);
        let opts = Options {
            unpacked: Some(u),
            ..Default::default()
        };
        let t = Instant::now();
        let _ = simulate_observed(&package, &opts, &mut [&mut s]);
        let init = (s.0.unwrap() - t).as_secs_f64() * 1e3;
        let mut s = Started(None);
        let t = Instant::now();
        let _ = simulate_observed(&package, &Options::default(), &mut [&mut s]);
        let whole = (s.0.unwrap() - t).as_secs_f64() * 1e3;
        println!(
            "open {open:.2} ms, unpack {unpack:.2} ms, init with unpacked {init:.2} ms, whole {whole:.2} ms"
        );
    }
}
