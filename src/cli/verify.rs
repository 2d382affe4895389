use crate::VerifyArgs;
pub fn run(_a: &VerifyArgs) -> Result<(), String> {
    Err("verify: not built yet".into())
}
