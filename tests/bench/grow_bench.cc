// placeholder: written with its module
