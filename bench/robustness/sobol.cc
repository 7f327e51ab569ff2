// Placeholder translation unit of the robustness room (its estimators land here).
