# app targets are added by the scenes issue
