// Placeholder translation unit; removed when the renderer lands.
