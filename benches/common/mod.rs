//! What the benches share: the example preset made ready for the generated peristome kernels.

use peristome::kernels::Peristome;
use peristome_runtime::{ModelConfig, Settings, Surface};

/// The embedded example preset as a surface, with its dynamics settings (rtol 1e-10).
pub fn example() -> (Surface, Settings) {
    let (file, text) = peristome::presets::DEFAULT;
    let config = ModelConfig::parse(text, file).unwrap();
    let settings = Settings::from_dynamics(&config.dynamics);
    (Surface::new(config, file, &Peristome).unwrap(), settings)
}
