use crate::ConvergeArgs;
pub fn run(_a: &ConvergeArgs) -> Result<(), String> {
    Err("converge: not built yet".into())
}
