// Placeholder translation unit; removed when the glTF library lands.
