use crate::RenderArgs;
pub fn run(_a: &RenderArgs) -> Result<(), String> {
    Err("render: not built yet".into())
}
