hesa
