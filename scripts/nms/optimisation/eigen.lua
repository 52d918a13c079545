-- nms.optimisation.eigen: the dense linear algebra of CMA-ES (n <= ~30):
-- the identity, and the eigendecomposition of a symmetric matrix by cyclic
-- Jacobi rotations (nms.optimize.jacobi_eigen is E.jacobi).
local E = {}

function E.eye(n)
  local a = {}
  for i = 1, n do
    a[i] = {}
    for j = 1, n do a[i][j] = (i == j) and 1.0 or 0.0 end
  end
  return a
end

-- cyclic Jacobi: symmetric A -> eigenvalues d[i], eigenvectors as columns of V
function E.jacobi(A)
  local n = #A
  local a = {}
  for i = 1, n do a[i] = { table.unpack(A[i], 1, n) } end
  local v = E.eye(n)
  for _ = 1, 100 do
    local off, dia = 0.0, 0.0
    for p = 1, n do
      dia = dia + a[p][p] * a[p][p]
      for q = p + 1, n do off = off + a[p][q] * a[p][q] end
    end
    if off <= 1e-36 * dia or off == 0 then break end
    for p = 1, n - 1 do
      for q = p + 1, n do
        local apq = a[p][q]
        if apq ~= 0 then
          local theta = (a[q][q] - a[p][p]) / (2.0 * apq)
          local t = 1.0 / (math.abs(theta) + math.sqrt(theta * theta + 1.0))
          if theta < 0 then t = -t end
          local c = 1.0 / math.sqrt(t * t + 1.0)
          local s = t * c
          for k = 1, n do
            local akp, akq = a[k][p], a[k][q]
            a[k][p] = c * akp - s * akq
            a[k][q] = s * akp + c * akq
          end
          for k = 1, n do
            local apk, aqk = a[p][k], a[q][k]
            a[p][k] = c * apk - s * aqk
            a[q][k] = s * apk + c * aqk
          end
          for k = 1, n do
            local vkp, vkq = v[k][p], v[k][q]
            v[k][p] = c * vkp - s * vkq
            v[k][q] = s * vkp + c * vkq
          end
        end
      end
    end
  end
  local d = {}
  for i = 1, n do d[i] = a[i][i] end
  return d, v
end

return E
