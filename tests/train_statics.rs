//! Static equilibrium of trains on a rigid guideway (validation item 5).

use guideway::train::sml::{sml_train, SmlParams};
use guideway::train::train::{MagnetSystemSpec, Train};

#[test]
fn sml_statics_print() {
    let spec = sml_train(2, &SmlParams::default());
    let t = Train::build(&spec, &MagnetSystemSpec::default()).unwrap();
    println!("dofs {} poles {} {:?}", t.n_dofs(), t.n_poles(), t.statics);
}
