"""The equation-system core: builder, model, operation counting, trigonometric names."""
